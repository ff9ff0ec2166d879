#include <fednav/lidar/voxel_map.hpp>

#include <fednav/cloud/normals.hpp>
#include <fednav/cloud/voxel_grid.hpp>
#include <fednav/cloud/voxel_index.hpp>
#include <fednav/core/error.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace fednav::lidar {
namespace {

struct Voxel {
  Eigen::Vector3i key = Eigen::Vector3i::Zero();
  int count = 0;
  bool planar = false;
  bool dirty = false;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();
};

// The search visits the query's own voxel first, so that the bound is tight before the others.
constexpr int kOffsets[3] = {0, -1, 1};
constexpr int kMaxNeighbors = 16;

struct NearestSet;

}  // namespace

struct VoxelMap::Impl {
  VoxelMapConfig config;
  std::size_t max_points = 1;
  std::vector<Voxel> voxels;
  std::vector<Eigen::Vector3d> points;  // voxel v owns points[v·max_points, v·max_points + count)
  cloud::VoxelIndex index;
  std::size_t num_points = 0;

  void refit(Voxel& v) const {
    v.dirty = false;
    v.planar = false;
    v.normal.setZero();
    if (v.count < config.min_plane_points) return;
    const cloud::PlaneFit fit = cloud::fit_plane(v.sum_outer, v.sum, static_cast<std::size_t>(v.count));
    if (fit.normal.isZero() || fit.curvature > config.max_plane_curvature ||
        fit.planarity < config.min_plane_planarity) {
      return;
    }
    v.planar = true;
    v.normal = fit.normal;
  }

  // Offers the points of the 3x3x3 voxels around `query` to `nearest`, skipping the voxels that
  // cannot hold a point nearer than its current worst.
  void search(const Eigen::Vector3d& query, NearestSet& nearest) const;

  void rebuild_index() {
    index.clear();
    index.reserve(voxels.size());
    for (std::size_t i = 0; i < voxels.size(); ++i) index.insert(voxels[i].key, static_cast<std::uint32_t>(i));
  }
};

VoxelMap::VoxelMap(const VoxelMapConfig& config) : impl_(std::make_unique<Impl>()) {
  if (!(config.voxel_size > 0.0) || !std::isfinite(config.voxel_size)) {
    throw Error("VoxelMap: voxel_size must be a positive finite number, got " + std::to_string(config.voxel_size));
  }
  if (config.max_points_per_voxel < 1) {
    throw Error("VoxelMap: max_points_per_voxel must be at least 1, got " +
                std::to_string(config.max_points_per_voxel));
  }
  if (config.neighbor_plane_points != 0 &&
      (config.neighbor_plane_points < 3 || config.neighbor_plane_points > kMaxNeighbors)) {
    throw Error("VoxelMap: neighbor_plane_points must be 0 or in [3, " + std::to_string(kMaxNeighbors) + "], got " +
                std::to_string(config.neighbor_plane_points));
  }
  if (!(config.max_distance > 0.0)) {
    throw Error("VoxelMap: max_distance must be positive, got " + std::to_string(config.max_distance));
  }
  impl_->config = config;
  impl_->max_points = static_cast<std::size_t>(config.max_points_per_voxel);
}

VoxelMap::~VoxelMap() = default;
VoxelMap::VoxelMap(VoxelMap&&) noexcept = default;
VoxelMap& VoxelMap::operator=(VoxelMap&&) noexcept = default;

void VoxelMap::add(const std::vector<Eigen::Vector3d>& points_world) {
  Impl& m = *impl_;
  m.index.reserve(m.voxels.size() + points_world.size());
  for (const Eigen::Vector3d& p : points_world) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3i key = cloud::voxel_of(p, m.config.voxel_size);
    const auto next = static_cast<std::uint32_t>(m.voxels.size());
    const std::uint32_t v = m.index.insert(key, next);
    if (v == next) {
      m.voxels.push_back(Voxel{key});
      m.points.resize(m.voxels.size() * m.max_points);
    }
    Voxel& voxel = m.voxels[v];
    if (static_cast<std::size_t>(voxel.count) >= m.max_points) continue;
    m.points[v * m.max_points + static_cast<std::size_t>(voxel.count)] = p;
    ++voxel.count;
    ++m.num_points;
    voxel.sum += p;
    voxel.sum_outer += p * p.transpose();
    voxel.dirty = true;
  }
  for (Voxel& voxel : m.voxels) {
    if (voxel.dirty) m.refit(voxel);
  }
}

void VoxelMap::crop(const Eigen::Vector3d& center_world) {
  Impl& m = *impl_;
  const double max_sq = m.config.max_distance * m.config.max_distance;
  std::size_t kept = 0;
  for (std::size_t v = 0; v < m.voxels.size(); ++v) {
    const Eigen::Vector3d& first = m.points[v * m.max_points];
    if ((first - center_world).squaredNorm() > max_sq) {
      m.num_points -= static_cast<std::size_t>(m.voxels[v].count);
      continue;
    }
    if (kept != v) {
      m.voxels[kept] = m.voxels[v];
      std::copy_n(m.points.begin() + static_cast<std::ptrdiff_t>(v * m.max_points), m.voxels[v].count,
                  m.points.begin() + static_cast<std::ptrdiff_t>(kept * m.max_points));
    }
    ++kept;
  }
  if (kept == m.voxels.size()) return;
  m.voxels.resize(kept);
  m.points.resize(kept * m.max_points);
  m.rebuild_index();
}

void VoxelMap::clear() {
  impl_->voxels.clear();
  impl_->points.clear();
  impl_->index.clear();
  impl_->num_points = 0;
}

namespace {

// The k map points nearest a query found so far, ascending, within a squared-distance bound.
struct NearestSet {
  int k = 1;
  double bound = 0.0;
  std::array<double, kMaxNeighbors> dist{};
  std::array<const Eigen::Vector3d*, kMaxNeighbors> near{};
  int found = 0;
  std::uint32_t best_voxel = 0;  // the voxel of near[0]

  [[nodiscard]] double worst() const { return found < k ? bound : dist[static_cast<std::size_t>(k - 1)]; }

  // Inserts point p of voxel v at squared distance d2 < worst() into the sorted list.
  void insert(const Eigen::Vector3d* p, double d2, std::uint32_t v) {
    int j = std::min(found, k - 1);
    while (j > 0 && dist[static_cast<std::size_t>(j - 1)] > d2) {
      dist[static_cast<std::size_t>(j)] = dist[static_cast<std::size_t>(j - 1)];
      near[static_cast<std::size_t>(j)] = near[static_cast<std::size_t>(j - 1)];
      --j;
    }
    dist[static_cast<std::size_t>(j)] = d2;
    near[static_cast<std::size_t>(j)] = p;
    if (j == 0) best_voxel = v;
    found = std::min(found + 1, k);
  }
};

// The plane fitted to the k nearest points, when it passes the map's plane tests.
void fit_neighbor_plane(const NearestSet& nearest, const VoxelMapConfig& config, MapNeighbor& out) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  for (int i = 0; i < nearest.found; ++i) {
    const Eigen::Vector3d& p = *nearest.near[static_cast<std::size_t>(i)];
    sum += p;
    outer += p * p.transpose();
  }
  const cloud::PlaneFit fit = cloud::fit_plane(outer, sum, static_cast<std::size_t>(nearest.found));
  if (!fit.normal.isZero() && fit.curvature <= config.max_plane_curvature &&
      fit.planarity >= config.min_plane_planarity) {
    out.planar = true;
    out.normal = fit.normal;
  }
}

}  // namespace

void VoxelMap::Impl::search(const Eigen::Vector3d& query, NearestSet& nearest) const {
  const double s = config.voxel_size;
  const Eigen::Vector3i c = cloud::voxel_of(query, s);
  // Distance from the query to the faces of its voxel: the least distance to a neighbouring voxel.
  const Eigen::Vector3d low(query.x() - c.x() * s, query.y() - c.y() * s, query.z() - c.z() * s);
  const Eigen::Vector3d high = Eigen::Vector3d::Constant(s) - low;
  auto gap = [&](int axis, int offset) {
    const double g = offset < 0 ? low[axis] : (offset > 0 ? high[axis] : 0.0);
    return g * g;
  };
  for (int dx : kOffsets) {
    const double gx = gap(0, dx);
    if (gx >= nearest.worst()) continue;
    for (int dy : kOffsets) {
      const double gxy = gx + gap(1, dy);
      if (gxy >= nearest.worst()) continue;
      for (int dz : kOffsets) {
        if (gxy + gap(2, dz) >= nearest.worst()) continue;
        const std::uint32_t v = index.find(Eigen::Vector3i(c.x() + dx, c.y() + dy, c.z() + dz));
        if (v == cloud::VoxelIndex::kNone) continue;
        const Eigen::Vector3d* p = points.data() + static_cast<std::size_t>(v) * max_points;
        const Eigen::Vector3d* end = p + voxels[v].count;
        for (; p != end; ++p) {
          const double d2 = (*p - query).squaredNorm();
          if (d2 < nearest.worst()) nearest.insert(p, d2, v);
        }
      }
    }
  }
}

std::optional<MapNeighbor> VoxelMap::nearest(const Eigen::Vector3d& query, double max_distance) const {
  const Impl& m = *impl_;
  if (m.voxels.empty() || !query.allFinite()) return std::nullopt;
  const double s = m.config.voxel_size;
  NearestSet nearest;
  // The k nearest within the bound (k = 1 when neighbour planes are off).
  nearest.k = std::clamp(m.config.neighbor_plane_points, 1, kMaxNeighbors);
  // The correspondence must lie within max_distance, but a neighbour plane's support is a property
  // of the map, not of the gate: its points are searched up to a voxel away (the reach of the
  // 3x3x3 search). Else a gate smaller than the map's point spacing (0.1 m against a young map
  // subsampled at 0.25 m) finds too few neighbours for any plane.
  nearest.bound = nearest.k > 1 ? std::pow(std::max(max_distance, s), 2) : max_distance * max_distance;
  m.search(query, nearest);
  if (nearest.found == 0 || nearest.dist[0] > max_distance * max_distance) return std::nullopt;
  const Voxel& voxel = m.voxels[nearest.best_voxel];
  MapNeighbor out{*nearest.near[0], voxel.normal, voxel.planar, voxel.planar, nearest.dist[0]};
  if (!out.planar && m.config.neighbor_plane_points >= 3 && nearest.found == nearest.k) {
    fit_neighbor_plane(nearest, m.config, out);
  }
  return out;
}

std::size_t VoxelMap::num_voxels() const { return impl_->voxels.size(); }
std::size_t VoxelMap::num_points() const { return impl_->num_points; }
const VoxelMapConfig& VoxelMap::config() const { return impl_->config; }

std::vector<Eigen::Vector3d> VoxelMap::points() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(impl_->num_points);
  for (std::size_t v = 0; v < impl_->voxels.size(); ++v) {
    const auto begin = impl_->points.begin() + static_cast<std::ptrdiff_t>(v * impl_->max_points);
    out.insert(out.end(), begin, begin + impl_->voxels[v].count);
  }
  return out;
}

}  // namespace fednav::lidar
