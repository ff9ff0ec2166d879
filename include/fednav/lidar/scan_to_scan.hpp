#pragma once
/// @file
/// The paper's LiDAR odometry (docs/paper.md §3): each scan registered to a reference scan, the
/// keyframe, by the Fig. 2 pipeline (downsampling, Voxel-SIFT keypoints and descriptors, descriptor
/// matching, RANSAC, ICP on the keypoints, k-d tree ICP on the full clouds), the motions chained.
/// The odometry's mode OdometryMode::kPaper (odometry.hpp) runs it in place of the scan-to-map
/// registration; docs/lidar.md compares the two.
///
/// One registration, from the pose the odometry predicts for the scan:
///  1. the scan (de-skewed, body frame) is moved into the keyframe's frame by the predicted motion
///     since the keyframe, so the pipeline finds the correction to the prediction;
///  2. the Fig. 2 pipeline registers it to the keyframe (registration::register_keypoints with
///     the keyframe's keypoints and k-d tree kept from when it became the keyframe); when that
///     fails, again on the pipeline's dense descriptors (PipelineConfig::dense_retry_spacing), as
///     registration::register_clouds retries: in the simulated office the Voxel-SIFT keypoints of
///     two 16-line scans often do not repeat enough for a consensus (on the circle, 489 of 668
///     scans find none);
///  3. its result is kept when the correction is within the bounds below (a wrong consensus in a
///     building's repeated structure moves the scan by a door's spacing); otherwise, or when the
///     keypoint stages fail, the pipeline's final stage alone (the k-d tree ICP on the full
///     clouds) runs from the prediction, when `icp_fallback` allows it;
///  4. along translation directions the registration leaves unconstrained (a corridor's axis) the
///     prediction is kept, as the scan-to-map ICP holds them (scan_to_map.hpp), and the covariance
///     is σ² H⁻¹ of the final ICP (H its normal equations, σ² its residual variance) in the
///     odometry's world axes about the body's position, as for the scan-to-map registration.
/// A scan becomes the keyframe once the body has moved `keyframe_distance` or turned
/// `keyframe_angle` from the keyframe; with both 0 every scan is registered to the one before.

#include <fednav/cloud/point_cloud.hpp>
#include <fednav/core/se3.hpp>
#include <fednav/features/keypoints.hpp>
#include <fednav/lidar/scan_to_map.hpp>
#include <fednav/registration/degeneracy.hpp>
#include <fednav/registration/icp.hpp>
#include <fednav/registration/pipeline.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <vector>

namespace fednav::lidar {

/// The Fig. 2 pipeline as the odometry runs it: the benchmark's settings, except Voxel-SIFT on a
/// 0.15 m grid (0.25 m finds too few keypoints in a 16-line scan of a plain office: on the first
/// 30 s of the simulated zigzag, keyframes 1 m apart and no dense retry, the keypoint stages failed
/// on 255 of 300 scans, at 0.15 m on 50)
/// and degenerate geometry is no failure (the odometry holds the prediction along the weak
/// directions).
[[nodiscard]] registration::PipelineConfig default_scan_to_scan_registration();

/// Settings of the paper's odometry mode.
struct ScanToScanConfig {
  /// A scan becomes the keyframe when the body is this far from the keyframe (m) ... ≥ 0; 0 and
  /// keyframe_angle 0 → every scan (the paper's scan after scan). Each registration of two 16-line
  /// scans a few cm apart keeps a little of the motion out: scan after scan the simulated 140 s
  /// zigzag has a mean error of 1.35 m, with keyframes 1 m or 0.2 rad apart 0.30 m (docs/lidar.md).
  double keyframe_distance = 1.0;
  /// ... or turned this far from it (rad). ≥ 0.
  double keyframe_angle = 0.2;
  /// The keypoint stages' result is refused when it moves the scan farther than this from the
  /// prediction (m), or than the prediction's own search width when that is larger ... > 0.
  double max_correction = 0.5;
  /// ... or turns it farther (rad). > 0.
  double max_correction_angle = 0.2;
  /// When the keypoint stages fail or are refused: the fine ICP alone from the prediction.
  /// false → the scan is rejected.
  bool icp_fallback = true;
  /// The Fig. 2 pipeline. Not used: `method` (voxel_sift, and the fine ICP for the fallback),
  /// `max_fine_points` (every downsampled point is registered) and `coarse_retry_scale` (the
  /// dense retry alone).
  registration::PipelineConfig registration = default_scan_to_scan_registration();
};

/// How a scan was registered to the keyframe.
enum class ScanToScanStage {
  kKeypoints,  ///< the whole Fig. 2 pipeline (on Voxel-SIFT keypoints or its dense descriptors)
  kFineIcp,    ///< its final ICP alone, from the prediction
  kFailed,     ///< neither (the result's failure says why)
};

/// What one registration to the keyframe gives.
struct ScanToScanResult {
  /// The registration in the scan-to-map odometry's terms: the pose (world), the information in
  /// world axes about the body position, the residual variance, the degeneracy and held directions.
  ScanToMapResult registration;
  ScanToScanStage stage = ScanToScanStage::kFailed;
};

/// The keyframe and the registrations to it.
class ScanToScan {
 public:
  /// `degeneracy`: the thresholds below which a translation direction is held at the prediction.
  /// Throws fednav::Error when the configuration is out of range.
  ScanToScan(const ScanToScanConfig& config, const registration::DegeneracyThresholds& degeneracy);
  ~ScanToScan();
  ScanToScan(ScanToScan&&) noexcept;
  ScanToScan& operator=(ScanToScan&&) noexcept;

  /// The points (body frame) as the pipeline registers them: downsampled at its voxel size.
  [[nodiscard]] std::vector<Eigen::Vector3d> downsample(const std::vector<Eigen::Vector3d>& points_body) const;
  [[nodiscard]] bool has_keyframe() const;
  /// Points of the keyframe (0 without one).
  [[nodiscard]] std::size_t keyframe_size() const;
  /// Registers `points` (downsample's output) to the keyframe from `T_world_predicted`;
  /// `search_distance` (m) widens max_correction when larger. Needs a keyframe.
  [[nodiscard]] ScanToScanResult register_scan(const std::vector<Eigen::Vector3d>& points, const SE3& T_world_predicted,
                                               double search_distance) const;
  /// Makes the scan at `T_world_body` the keyframe when there is none or the body has moved or
  /// turned beyond the keyframe thresholds; true when it did.
  bool offer_keyframe(const std::vector<Eigen::Vector3d>& points, const SE3& T_world_body);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fednav::lidar
