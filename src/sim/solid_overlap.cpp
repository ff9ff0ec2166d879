#include <fednav/sim/solid_overlap.hpp>

#include <algorithm>
#include <limits>
#include <numeric>
#include <tuple>

namespace fednav::sim {
namespace {

Eigen::AlignedBox3d bounds(const std::vector<Eigen::Vector3d>& points) {
  Eigen::AlignedBox3d box;
  for (const auto& p : points) box.extend(p);
  return box;
}

std::pair<double, double> project(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& axis) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& p : points) {
    const double s = p.dot(axis);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  return {lo, hi};
}

double overlap_on(const ConvexPart& a, const ConvexPart& b, const Eigen::Vector3d& axis) {
  const auto [a_lo, a_hi] = project(a.vertices, axis);
  const auto [b_lo, b_hi] = project(b.vertices, axis);
  return std::min(a_hi - b_lo, b_hi - a_lo);
}

}  // namespace

ConvexPart prism_part(const Footprint& footprint, int object) {
  ConvexPart part;
  part.object = object;
  const auto& c = footprint.corners;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector2d d = (c[(i + 1) % c.size()] - c[i]).normalized();
    part.face_axes.emplace_back(d.y(), -d.x(), 0.0);  // outward for counter-clockwise corners
    part.edges.emplace_back(d.x(), d.y(), 0.0);
    part.vertices.emplace_back(c[i].x(), c[i].y(), footprint.z_min);
    part.vertices.emplace_back(c[i].x(), c[i].y(), footprint.z_max);
  }
  part.face_axes.push_back(Eigen::Vector3d::UnitZ());
  part.edges.push_back(Eigen::Vector3d::UnitZ());
  part.box = bounds(part.vertices);
  return part;
}

ConvexPart triangle_part(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, int object,
                         int mesh_face) {
  ConvexPart part;
  part.object = object;
  part.mesh_face = mesh_face;
  part.vertices = {a, b, c};
  const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
  part.face_axes.push_back(n);
  for (const auto& [p, q] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
    const Eigen::Vector3d e = (q - p).normalized();
    part.edges.push_back(e);
    part.face_axes.push_back(n.cross(e));
  }
  part.box = bounds(part.vertices);
  return part;
}

double overlap_depth(const ConvexPart& a, const ConvexPart& b) {
  double depth = std::numeric_limits<double>::infinity();
  for (const auto* axes : {&a.face_axes, &b.face_axes}) {
    for (const auto& axis : *axes) {
      depth = std::min(depth, overlap_on(a, b, axis));
      if (depth <= 0.0) return depth;
    }
  }
  for (const auto& ea : a.edges) {
    for (const auto& eb : b.edges) {
      const Eigen::Vector3d axis = ea.cross(eb);
      if (axis.norm() < 1e-9) continue;  // parallel edges: covered by the face axes
      depth = std::min(depth, overlap_on(a, b, axis.normalized()));
      if (depth <= 0.0) return depth;
    }
  }
  return depth;
}

std::optional<Interpenetration> find_interpenetration(const std::vector<ConvexPart>& parts, double tolerance) {
  std::vector<std::size_t> order(parts.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return parts[i].box.min().x() < parts[j].box.min().x(); });
  std::optional<Interpenetration> best;
  const auto key = [&](const Interpenetration& c) {
    const ConvexPart &a = parts[c.first], &b = parts[c.second];
    return std::tuple(b.object, a.object, b.mesh_face, a.mesh_face);
  };
  for (std::size_t oi = 0; oi < order.size(); ++oi) {
    const ConvexPart& a = parts[order[oi]];
    for (std::size_t oj = oi + 1; oj < order.size(); ++oj) {
      const ConvexPart& b = parts[order[oj]];
      // Parts that interpenetrate overlap on every axis, so their boxes do (flat parts: by zero).
      if (b.box.min().x() > a.box.max().x()) break;  // sorted: no later part reaches a
      if (a.object == b.object && a.mesh_face < 0 && b.mesh_face < 0) continue;
      const Eigen::Vector3d lo = a.box.min().cwiseMax(b.box.min()), hi = a.box.max().cwiseMin(b.box.max());
      if (((hi - lo).array() < 0.0).any()) continue;
      const double depth = overlap_depth(a, b);
      if (depth <= tolerance) continue;
      // Order the pair: lower object (then lower face) first.
      const bool a_first = std::tie(a.object, a.mesh_face) < std::tie(b.object, b.mesh_face);
      const Interpenetration c{a_first ? order[oi] : order[oj], a_first ? order[oj] : order[oi], depth};
      if (!best || key(c) < key(*best)) best = c;
    }
  }
  return best;
}

}  // namespace fednav::sim
