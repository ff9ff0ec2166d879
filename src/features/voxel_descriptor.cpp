#include "features/voxel_descriptor.hpp"

#include <fednav/cloud/normals.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace fednav::features::detail {
namespace {

/// Half-width of the descriptor region in cells (the region is 8 cells wide).
constexpr double region_half_cells = 4.0;

/// Per-voxel point moments relative to the grid origin, for normals of 3x3x3-voxel neighbourhoods:
/// count, Σp (3) and the upper triangle of Σppᵀ (xx xy xz yy yz zz), one record per voxel, so that
/// the 27-voxel sums read 27 contiguous records (this sum is most of the descriptor's time).
using Moment = Eigen::Matrix<double, 10, 1>;

std::vector<Moment> moments_of(const cloud::PointCloud& cloud, const SparseVoxels& g) {
  // Summed in locals, stored once per voxel: adding into m[v] point by point made every addition
  // wait for the previous store (more than half of the descriptor's time). Same sums, same order.
  std::vector<Moment> m(g.size());
  for (std::size_t v = 0; v < g.size(); ++v) {
    double n = 0.0, x = 0.0, y = 0.0, z = 0.0, xx = 0.0, xy = 0.0, xz = 0.0, yy = 0.0, yz = 0.0, zz = 0.0;
    for (std::uint32_t k = g.point_begin[v]; k < g.point_begin[v + 1]; ++k) {
      const Eigen::Vector3d p = cloud.points[g.point_index[k]] - g.origin;
      n += 1.0;
      x += p.x();
      y += p.y();
      z += p.z();
      xx += p.x() * p.x();
      xy += p.x() * p.y();
      xz += p.x() * p.z();
      yy += p.y() * p.y();
      yz += p.y() * p.z();
      zz += p.z() * p.z();
    }
    m[v] << n, x, y, z, xx, xy, xz, yy, yz, zz;
  }
  return m;
}

/// Normals of occupied voxels, computed on first use from the points of the 3x3x3 voxels around.
class VoxelNormals {
 public:
  VoxelNormals(const std::vector<Moment>& m, const std::vector<std::int32_t>& neighbours)
      : m_(m), neighbours_(neighbours), normal_(m.size()), state_(m.size(), 0) {}

  const std::optional<Eigen::Vector3d>& operator()(std::uint32_t v) {
    if (state_[v] == 0) {
      Moment total = Moment::Zero();
      const std::int32_t* nbr = &neighbours_[27 * static_cast<std::size_t>(v)];
      for (int q = 0; q < 27; ++q) {
        if (nbr[q] >= 0) total += m_[static_cast<std::size_t>(nbr[q])];
      }
      Eigen::Matrix3d outer;
      outer << total[4], total[5], total[6], total[5], total[7], total[8], total[6], total[8], total[9];
      const cloud::PlaneFit fit = cloud::fit_plane(outer, total.segment<3>(1), static_cast<std::size_t>(total[0]));
      if (fit.normal != Eigen::Vector3d::Zero()) normal_[v] = fit.normal;
      state_[v] = 1;
    }
    return normal_[v];
  }

 private:
  const std::vector<Moment>& m_;
  const std::vector<std::int32_t>& neighbours_;
  std::vector<std::optional<Eigen::Vector3d>> normal_;
  std::vector<std::uint8_t> state_;
};

/// Adds `weight` to a histogram of `bins` bins over [lo, hi], split linearly between the two
/// nearest bin centres (soft binning: small angle changes move mass smoothly).
void add_soft(float* hist, int bins, double value, double lo, double hi, double weight) {
  const double x = std::clamp((value - lo) / (hi - lo) * bins - 0.5, 0.0, bins - 1.0);
  const int i = std::min(static_cast<int>(x), bins - 1);
  const double f = x - i;
  hist[i] += static_cast<float>(weight * (1.0 - f));
  if (i + 1 < bins) hist[i + 1] += static_cast<float>(weight * f);
}

struct Sample {
  Eigen::Vector3d d;  ///< centroid − keypoint, m
  std::uint32_t voxel;
};

// The region around keypoint kp: the occupied cells of g whose centroids lie within `radius`
// (the sphere inscribed in the 8x8x8-cell cube: rotation-invariant support), and the frame's z
// axis, the least-spread PCA axis of the region turned towards the viewpoint (no value when the
// region is too small). Only z is used: an in-plane axis (largest PCA axis) flips on
// near-isotropic regions, and the FPFH angles are invariant to rotations about z anyway.
std::optional<Eigen::Vector3d> region_samples(const SparseVoxels& g, const std::vector<Moment>& moments,
                                              const Eigen::Vector3d& kp, double cell, double radius,
                                              const Eigen::Vector3d& viewpoint, std::vector<Sample>& samples) {
  const int reach = static_cast<int>(std::ceil(region_half_cells)) + 1;
  const Eigen::Vector3i c = ((kp - g.origin) / cell).array().floor().cast<int>();
  samples.clear();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  double weight_sum = 0.0;
  g.for_each_in_box(c - Eigen::Vector3i::Constant(reach), c + Eigen::Vector3i::Constant(reach), [&](std::uint32_t v) {
    const Eigen::Vector3d centroid = moments[v].segment<3>(1) / moments[v][0] + g.origin;
    const Eigen::Vector3d d = centroid - kp;
    const double r = d.norm();
    if (r >= radius) return;
    samples.push_back({d, v});
    const double w = radius - r;  // nearer samples weigh more in the frame (as in SHOT)
    scatter.noalias() += w * d * d.transpose();
    weight_sum += w;
  });
  if (samples.size() < 3 || !(weight_sum > 0.0)) return std::nullopt;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(scatter / weight_sum);
  Eigen::Vector3d z = es.eigenvectors().col(0).normalized();
  if (!z.allFinite()) return std::nullopt;
  if (z.dot(viewpoint - kp) < 0.0) z = -z;
  return z;
}

// The descriptor histograms of one keypoint into `row`: per sample, the FPFH angles (α, φ, θ) of
// its cell's normal in the Darboux frame at the keypoint (u = z), soft-binned into its sub-region.
void fill_histograms(const std::vector<Sample>& samples, const Eigen::Vector3d& z, double radius, int bins,
                     VoxelNormals& normal_of, float* row) {
  const Eigen::Vector3d& u = z;
  for (const Sample& s : samples) {
    const double r = s.d.norm();
    if (r < 1e-9) continue;
    const std::optional<Eigen::Vector3d>& n_opt = normal_of(s.voxel);
    if (!n_opt) continue;
    Eigen::Vector3d n = *n_opt;
    if (n.dot(u) < 0.0) n = -n;  // normal signs are arbitrary in a voxel: fold them onto u
    const Eigen::Vector3d dc = s.d.cross(u);
    if (dc.norm() < 1e-9 * r) continue;
    const Eigen::Vector3d v = dc.normalized();
    const Eigen::Vector3d w = u.cross(v);
    const double alpha = v.dot(n);
    const double phi = u.dot(s.d) / r;
    const double theta = std::atan2(w.dot(n), u.dot(n));
    // Sub-region: the half-space above or below the frame's x-y plane, times four radial shells.
    const int region = std::min(static_cast<int>(4.0 * r / radius), 3) + (s.d.dot(z) >= 0.0 ? 4 : 0);
    float* h = row + region * 3 * bins;
    add_soft(h, bins, alpha, -1.0, 1.0, 1.0);
    add_soft(h + bins, bins, phi, -1.0, 1.0, 1.0);
    add_soft(h + 2 * bins, bins, theta, -std::numbers::pi / 2, std::numbers::pi / 2, 1.0);
  }
}

}  // namespace

Descriptors describe_keypoints(const cloud::PointCloud& cloud, const SparseVoxels& detection_grid,
                               const std::vector<Eigen::Vector3d>& keypoints, const VoxelSiftConfig& config,
                               const std::vector<std::int32_t>* grid_neighbours) {
  const int bins = config.descriptor_bins;
  const int length = voxel_sift_descriptor_size(config);
  Descriptors out = Descriptors::Zero(static_cast<Eigen::Index>(keypoints.size()), length);
  if (keypoints.empty()) return out;
  const double cell = config.descriptor_cell > 0.0 ? config.descriptor_cell : config.voxel_size;
  std::optional<SparseVoxels> own;
  if (cell != detection_grid.voxel_size) own = build_sparse_voxels(cloud, cell, config.max_voxels);
  const SparseVoxels& g = own ? *own : detection_grid;
  const std::vector<Moment> moments = moments_of(cloud, g);
  const bool reuse = !own && grid_neighbours != nullptr;
  const std::vector<std::int32_t> own_neighbours = reuse ? std::vector<std::int32_t>{} : neighbours27(g);
  VoxelNormals normal_of(moments, reuse ? *grid_neighbours : own_neighbours);
  const double radius = region_half_cells * cell;
  std::vector<Sample> samples;
  for (std::size_t i = 0; i < keypoints.size(); ++i) {
    const std::optional<Eigen::Vector3d> z =
        region_samples(g, moments, keypoints[i], cell, radius, config.viewpoint, samples);
    if (!z) continue;
    fill_histograms(samples, *z, radius, bins, normal_of, out.row(static_cast<Eigen::Index>(i)).data());
    const float norm = out.row(static_cast<Eigen::Index>(i)).norm();
    if (norm > 0.f) out.row(static_cast<Eigen::Index>(i)) /= norm;
  }
  return out;
}

}  // namespace fednav::features::detail
