#pragma once
/// @file
/// The paper's registration (docs/paper.md §3, Fig. 2): downsample → Voxel-SIFT keypoints and
/// descriptors → descriptor matching → RANSAC (initial transform) → ICP on the keypoint clouds →
/// transform the source → ICP on the full (downsampled) clouds. Plus plain ICP from the initial
/// guess, the paper's baseline, as another method of the same call.
///
/// `register_clouds` is the library call the LiDAR odometry uses.

#include <fednav/cloud/point_cloud.hpp>
#include <fednav/features/keypoints.hpp>
#include <fednav/features/voxel_sift.hpp>
#include <fednav/registration/correspondences.hpp>
#include <fednav/registration/icp.hpp>
#include <fednav/registration/ransac.hpp>
#include <fednav/registration/registration_result.hpp>

#include <optional>
#include <string>

namespace fednav::registration {

/// Which registration to run.
enum class Method {
  voxel_sift,  ///< the paper's pipeline (global: ignores the initial guess)
  icp,         ///< plain point-to-point ICP from the initial guess (the paper's baseline)
  icp_plane,   ///< point-to-plane ICP from the initial guess
};

/// "voxel-sift", "icp", "icp-plane".
[[nodiscard]] const char* to_string(Method method);
/// The inverse of to_string; throws fednav::Error naming the accepted values.
[[nodiscard]] Method parse_method(const std::string& name);

/// ICP on the keypoint clouds: point-to-point, 20 iterations, pairs within 0.5 m (the scale of the
/// RANSAC inlier threshold), few pairs accepted, no overlap or degeneracy checks.
[[nodiscard]] IcpConfig default_keypoint_icp_config();
/// ICP on the full clouds: point-to-plane, at most 50 iterations, pairs within 1 m shrinking to
/// 0.3 m (3 voxels) with the residual, ε = 1e-4 m and 1e-4 rad, at least 20 % of the source paired.
[[nodiscard]] IcpConfig default_fine_icp_config();

/// Settings of every stage. The defaults are those of the benchmark (0.1 m voxels, LiDAR scans).
struct PipelineConfig {
  Method method = Method::voxel_sift;
  /// Voxel edge of the downsampling of both clouds (m); 0 → clouds used as given.
  double voxel_size = 0.1;
  /// The fine ICP (and the target's normals and k-NN graph, its largest cost) use at most this many
  /// points of each downsampled cloud, a fixed pseudo-random choice; keypoints are still found on
  /// every point. A 64-line frame keeps ~49k points at 0.1 m; on 15k of them the KITTI sweep's
  /// errors stay ≤ 0.01° / 2.2 mm (all 49k: 0.001° / 0.2 mm) at 0.6x the time (docs/registration.md).
  /// 16-line scans at 0.1 m (~14k points) are not thinned. 0 → all.
  std::size_t max_fine_points = 15000;
  /// Keypoint detector and descriptor (features/voxel_sift.hpp).
  features::VoxelSiftConfig keypoints;
  /// Fewer keypoints than this in either cloud → Failure::too_few_keypoints. ≥ 3.
  std::size_t min_keypoints = 10;
  MatchConfig matching;
  /// When RANSAC finds no consensus on `matching`'s matches, matching is repeated with these
  /// looser settings (no mutual check, ratio 0.95) and RANSAC run again; nullopt → no second try.
  std::optional<MatchConfig> fallback_matching = MatchConfig{0.95, false, 0};
  RansacConfig ransac;
  /// A RANSAC result short of ransac.min_inliers but with at least this many inliers (a scan with
  /// few keypoints: the room seen at 170° has 7 matches, 4 of them right) goes on through the ICP
  /// stages and is kept only when verified there: the fine ICP must converge with at least
  /// small_consensus_min_close_fitness of the source points within its final correspondence
  /// distance (instead of fine_icp.min_close_fitness). Else the result stays no_consensus. ≥ 3;
  /// 0 → off (below min_inliers is always a failure).
  std::size_t small_consensus_min_inliers = 4;
  /// Range [0, 1]; higher → fewer small consensus sets accepted.
  double small_consensus_min_close_fitness = 0.8;
  // --- fallbacks of the voxel_sift method, tried in this order while the result is a failure other
  // than degenerate geometry (no consensus, or a consensus the fine ICP does not verify); each
  // goes through matching, RANSAC and both ICPs with the same checks, so a wrong transform is
  // still rejected. They cost time only when the first try fails.
  /// Keypoints of a voxel grid this many times coarser (descriptor cells grow with it). Coarse
  /// keypoints repeat better between real viewpoints of sparse scans (MulRan keyframes 2–5 m
  /// apart: chance-corrected repeatability 0.05 at 0.25 m voxels, 0.30 at 0.75 m), fine ones
  /// locate better. 0 → off; else > 1.
  double coarse_retry_scale = 3.0;
  /// m; descriptors at the centroids of a grid this wide over each cloud instead of at keypoints
  /// (dense matching, as the FPFH pipelines of PCL and Open3D do), for viewpoints whose keypoints
  /// do not repeat: on the MulRan pairs it turns 4/10 pairs found into 10/10. 0 → off.
  double dense_retry_spacing = 1.5;
  /// Descriptor cell of the dense retry, as a multiple of the keypoints' cell (2: an 8-cell region
  /// 4 m wide at the default 0.25 m voxels). > 0.
  double dense_retry_cell_scale = 2.0;
  /// ICP on the keypoint clouds, from the RANSAC transform: point-to-point, pairs within the
  /// RANSAC inlier threshold. Its failure is not fatal (the RANSAC transform is kept).
  IcpConfig keypoint_icp = default_keypoint_icp_config();
  /// ICP on the full clouds: after the keypoint stages (voxel_sift), or from the initial guess
  /// (icp, icp_plane: `method` is then overridden).
  IcpConfig fine_icp = default_fine_icp_config();
  /// Neighbours for the PCA normals of the target (point-to-plane and the degeneracy measure).
  int normal_neighbors = 10;
};

/// Registers `source` to `target`: T_target_source with p_target = T p_source. `initial_guess` is
/// the start of the ICP methods; the voxel_sift method is global and does not use it. Every stage
/// is timed (result.timings). Failures (too few points or keypoints, no consensus, no overlap,
/// degenerate geometry, no convergence) come back as a result with `converged` false and the
/// reason; bad configurations throw fednav::Error.
[[nodiscard]] RegistrationResult register_clouds(const cloud::PointCloud& source, const cloud::PointCloud& target,
                                                 const PipelineConfig& config = {}, const SE3& initial_guess = SE3());

/// The descriptors of the dense retry (PipelineConfig::dense_retry_spacing, > 0): at the centroids
/// of a grid of that spacing over `cloud`, cells dense_retry_cell_scale times the keypoints',
/// regions without points left out. For callers of register_keypoints that keep them.
[[nodiscard]] features::Keypoints dense_retry_keypoints(const cloud::PointCloud& cloud, const PipelineConfig& config);

/// The stages after detection, for callers that keep keypoints (the odometry's map): match →
/// RANSAC → keypoint ICP → fine ICP of `source_points` against `target`. Timings of those stages only.
[[nodiscard]] RegistrationResult register_keypoints(const features::Keypoints& source_keypoints,
                                                    const features::Keypoints& target_keypoints,
                                                    const std::vector<Eigen::Vector3d>& source_points,
                                                    const IcpTarget& target, const PipelineConfig& config = {});

}  // namespace fednav::registration
