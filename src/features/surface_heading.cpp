#include "features/surface_heading.hpp"

#include "features/sparse_voxels.hpp"

#include <Eigen/Eigenvalues>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

namespace fednav::features::detail {
namespace {

/// Point moments of one cell, relative to a reference point (keeps the sums well conditioned).
struct Moments {
  int count = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::array<double, 6> outer{};  ///< Σ xx, xy, xz, yy, yz, zz
};

/// Cell coordinates within ±2^20 of the reference point's cell pack into 21 bits per axis.
constexpr double max_cell_offset = double(1 << 20);

/// The packed key of the cell holding offset d from the reference, or nothing beyond
/// max_cell_offset cells on an axis (more than 500 km at 0.5 m cells: no patch of the scene).
std::optional<std::uint64_t> cell_key(const Eigen::Vector3d& d, double inv_cell) {
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    const double c = std::floor(d[a] * inv_cell);
    if (!(std::fabs(c) < max_cell_offset)) return std::nullopt;
    key |= static_cast<std::uint64_t>(static_cast<std::int64_t>(c) + (1 << 20)) << (21 * a);
  }
  return key;
}

std::vector<Moments> cell_moments(const cloud::PointCloud& cloud, const Eigen::Vector3d& reference, double cell) {
  const double inv_cell = 1.0 / cell;
  FlatIndex index;
  index.reserve(cloud.size() / 8 + 16);
  std::vector<Moments> cells;
  // Consecutive points of a scan mostly share a cell: the last key found skips most hash probes.
  std::uint64_t last_key = ~std::uint64_t{0};
  std::uint32_t id = 0;
  for (const auto& p : cloud.points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d d = p - reference;
    const std::optional<std::uint64_t> cell = cell_key(d, inv_cell);
    if (!cell) continue;
    const std::uint64_t key = *cell;
    if (key != last_key) {
      id = index.find_or_insert(key, static_cast<std::uint32_t>(cells.size()));
      if (id == cells.size()) cells.emplace_back();
      last_key = key;
    }
    Moments& m = cells[id];
    ++m.count;
    m.sum += d;
    m.outer[0] += d.x() * d.x();
    m.outer[1] += d.x() * d.y();
    m.outer[2] += d.x() * d.z();
    m.outer[3] += d.y() * d.y();
    m.outer[4] += d.y() * d.z();
    m.outer[5] += d.z() * d.z();
  }
  return cells;
}

/// Unit normals of the planar patches.
std::vector<Eigen::Vector3d> planar_patch_normals(const cloud::PointCloud& cloud, double cell) {
  std::vector<Eigen::Vector3d> normals;
  Eigen::Vector3d reference = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  for (const auto& p : cloud.points)
    if (p.allFinite()) {
      reference = p;
      break;
    }
  if (!reference.allFinite()) return normals;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  for (const Moments& m : cell_moments(cloud, reference, cell)) {
    if (m.count < 6) continue;
    const Eigen::Vector3d mean = m.sum / m.count;
    Eigen::Matrix3d cov;
    cov << m.outer[0], m.outer[1], m.outer[2], m.outer[1], m.outer[3], m.outer[4], m.outer[2], m.outer[4], m.outer[5];
    cov = cov / m.count - mean * mean.transpose();
    es.computeDirect(cov);
    const Eigen::Vector3d lambda = es.eigenvalues();  // ascending
    // Planar: a flat patch, not a single scan line (whose two small spreads are alike).
    if (!(lambda[0] < 0.1 * lambda[1] && lambda[1] > 0.05 * lambda[2])) continue;
    normals.push_back(es.eigenvectors().col(0));
  }
  return normals;
}

/// The peak of a circular histogram, smoothed by a Gaussian of `sigma` bins and refined by a
/// parabola through the peak and its neighbours; in bins, or NaN when the histogram is empty.
double smoothed_peak(const std::vector<double>& h, int sigma) {
  const int n = static_cast<int>(h.size());
  std::vector<double> s(h.size(), 0.0);
  double total = 0.0;
  for (int b = 0; b < n; ++b) {
    total += h[b];
    if (h[b] == 0.0) continue;
    for (int i = -3 * sigma; i <= 3 * sigma; ++i)
      s[((b + i) % n + n) % n] += h[b] * std::exp(-0.5 * i * i / double(sigma * sigma));
  }
  if (total == 0.0) return std::numeric_limits<double>::quiet_NaN();
  int best = 0;
  for (int b = 1; b < n; ++b)
    if (s[b] > s[best]) best = b;
  const double l = s[(best + n - 1) % n], c = s[best], r = s[(best + 1) % n];
  const double curvature = l - 2.0 * c + r;
  return best + 0.5 + (curvature < 0.0 ? 0.5 * (l - r) / curvature : 0.0);  // bin centres at b + 0.5
}

/// Adds a vote for x in [0, period) (any real x, wrapped) to a circular histogram.
void vote(std::vector<double>& h, double x, double period) {
  const double u = x / period - std::floor(x / period);
  h[static_cast<std::size_t>(u * static_cast<double>(h.size())) % h.size()] += 1.0;
}

}  // namespace

double dominant_surface_heading(const cloud::PointCloud& cloud, double cell) {
  constexpr double quarter = std::numbers::pi / 2.0;
  std::vector<double> h(360, 0.0);  // over 4ψ: a quarter of a degree of ψ per bin
  for (const Eigen::Vector3d& n : planar_patch_normals(cloud, cell)) {
    if (std::fabs(n.z()) > 0.25) continue;       // floors, ceilings, slopes: no heading
    vote(h, std::atan2(n.y(), n.x()), quarter);  // a normal, its opposite and quarter turns agree
  }
  const double peak = smoothed_peak(h, 4);  // σ: one degree of ψ
  if (std::isnan(peak)) return 0.0;
  return std::fmod(peak / static_cast<double>(h.size()) * quarter + quarter, quarter);
}

}  // namespace fednav::features::detail
