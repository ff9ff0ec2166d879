#pragma once
/// @file
/// Voxel-SIFT, the paper's keypoint detector and descriptor (docs/paper.md §2, eqs. 5–7).
///
/// Detector: the cloud becomes a sparse voxel grid M, laid along the scene's dominant vertical
/// surfaces so that it cuts them alike whatever the sensor's heading (align_grid). By default each
/// occupied voxel holds its point count, normalised, at the centroid of its points (VoxelMass); the
/// scale space is M_k = M ⊗ G(kδ), k = 1..K, with the 3D Gaussian of eq. 6 (a product of three 1D
/// Gaussians); DoG_k = M_{k+1} − M_k (eq. 7), scale-normalised. The scale space is sampled where
/// keypoints can be, at the occupied voxels, found through an 8x8x8 block index (memory grows with
/// the number of points, never with the cloud's extent). Keypoints are DoG extrema over the 3x3x3
/// voxels of their own and both adjacent scales with enough contrast; a quadratic fit over the
/// neighbourhood gives the sub-voxel position and the Hessian for SIFT's edge test (the two
/// strongest curvatures of one sign and ratio below edge_ratio); each keypoint is the input point
/// nearest its refined position.
///
/// Descriptor: the region of 8x8x8 cells centred on the keypoint (as its inscribed sphere), with a
/// z axis from PCA of the region turned towards the viewpoint, split into 8 sub-regions (the
/// volume of 4x4x4 cells each): above / below the x-y plane times four radial shells; in each, a
/// histogram of the FPFH angle triplet (α, φ, θ of Rusu 2009) between the z axis and the normals
/// of the occupied cells; concatenated and L2-normalised.

#include <fednav/cloud/point_cloud.hpp>
#include <fednav/features/keypoints.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace fednav::features {

/// What one voxel of M holds (docs/paper.md §2, Voxel-SIFT step 1: the paper leaves it open).
enum class VoxelMass {
  /// One unit per occupied voxel: depends on how the grid cuts the surfaces (a wall turned 30° to
  /// the grid occupies 1.37x as many voxels per metre), so keypoints move when the cloud turns.
  occupancy,
  /// The voxel's points weighted by 1/(local point density): a surface-area measure.
  density,
  /// The voxel's point count over the mean count per occupied voxel: the Gaussian sum then equals
  /// (to second order) the sum over the points themselves, independent of the grid; keypoints
  /// follow the points' density as well as the geometry.
  points,
};

/// Voxel-SIFT parameters; the defaults suit a 16-line spinning LiDAR scan (ranges to ~60 m).
struct VoxelSiftConfig {
  // --- grid and scale space
  /// m, edge of a voxel of M. Smaller → finer keypoints, more work. (0, ∞).
  double voxel_size = 0.25;
  /// δ of eq. 6, in voxels: level k has σ_k = k δ. (0, ∞).
  double base_scale = 0.6;
  /// K, number of Gaussian levels, [4, 8]: K − 1 DoG levels, extrema on the K − 3 inner ones.
  int levels = 5;
  /// Mass of M (see VoxelMass). points: the most repeatable under motion (chance-corrected 0.73
  /// vs 0.53 for occupancy on sad_16line_ring/first turned 30°, docs/features.md).
  VoxelMass mass = VoxelMass::points;
  /// Gaussian kernels are cut at this many σ. Higher → more exact, slower. [2, 4].
  double kernel_extent = 2.5;
  /// DoG_k is multiplied by (σ_mid/δ)^p. p = 1: Lindeberg's σ²∇² normalisation of a volume;
  /// p = 2 also undoes the 1/σ fall-off of a blurred surface (LiDAR points sample surfaces). [0, 4].
  double scale_exponent = 2.0;
  // --- keypoint selection
  /// Minimum |scale-normalised DoG| (mass units: an average voxel weighs one) of an extremum,
  /// before and after refinement. Higher → fewer, stronger keypoints. ≥ 0.
  double contrast_threshold = 0.02;
  /// Maximum ratio of the largest to the smallest |eigenvalue| of the spatial Hessian of DoG
  /// (SIFT's edge test in 3D; also rejects plane-like responses). Lower → stricter. ≥ 1.
  double edge_ratio = 12.0;
  /// Sub-voxel offsets beyond this (voxels, any axis) reject the extremum as unstable. > 0.
  double max_offset = 1.0;
  /// Lay the grid along the scene's dominant vertical surfaces (their heading modulo a quarter
  /// turn, from the normals of planar patches) rather than along the cloud's axes: a wall cut
  /// obliquely by the grid gives staircase responses that change with the sensor's heading. For
  /// a gravity-aligned sensor (z up); false keeps the cloud's own axes.
  bool align_grid = true;
  /// Refuse clouds with more occupied voxels than this (bounded memory).
  std::size_t max_voxels = 4'000'000;
  // --- descriptor
  /// Compute descriptors (otherwise `descriptors` stays empty).
  bool describe = true;
  /// m, edge of a descriptor cell; the region is 8 cells wide. 0 → voxel_size.
  double descriptor_cell = 0.0;
  /// Bins per angle feature (α, φ, θ) per sub-region; descriptor length 8 x 3 x bins. [2, 32].
  int descriptor_bins = 5;
  /// Normals and the local frame's z axis are turned towards this point (the sensor origin).
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();
};

/// Descriptor length for `config` (8 sub-regions x 3 features x bins).
[[nodiscard]] int voxel_sift_descriptor_size(const VoxelSiftConfig& config);

/// Voxel-SIFT keypoints (and descriptors when config.describe) of `cloud`; non-finite points are
/// ignored. `response` is |DoG| at the refined extremum. Throws fednav::Error on a bad
/// configuration or a cloud too large for the grid (see max_voxels); an empty cloud gives no
/// keypoints.
[[nodiscard]] Keypoints detect_voxel_sift(const cloud::PointCloud& cloud, const VoxelSiftConfig& config = {});

/// The Voxel-SIFT descriptor at arbitrary positions (e.g. another detector's keypoints), one row
/// each; the configuration's descriptor fields apply. Zero rows where the region holds < 3 cells.
[[nodiscard]] Descriptors describe_voxel_sift(const cloud::PointCloud& cloud,
                                              const std::vector<Eigen::Vector3d>& positions,
                                              const VoxelSiftConfig& config = {});

}  // namespace fednav::features
