#pragma once
/// @file
/// LiDAR odometry: each scan is de-skewed and registered against a local map of the previous
/// scans (scan-to-map), giving the pose, velocity and attitude of the body that sub-filter 1 of
/// the federated filter takes (docs/paper.md, eqs. 9–13), with a covariance and the registration's
/// degeneracy flag (a featureless corridor constrains nothing along it). In the paper's mode
/// (OdometryMode::kPaper) each scan is registered to a keyframe scan by the Fig. 2 pipeline
/// instead (scan_to_scan.hpp), with the same outputs. Design and settings: docs/lidar.md.

#include <fednav/core/se3.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/core/time.hpp>
#include <fednav/lidar/adaptive_threshold.hpp>
#include <fednav/lidar/scan_to_map.hpp>
#include <fednav/lidar/scan_to_scan.hpp>
#include <fednav/lidar/voxel_map.hpp>
#include <fednav/registration/registration_result.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fednav::lidar {

/// How the odometry finds itself again in its local map when the motion since the last registered
/// scan is not known well enough for tracking: after a gap in the scans (dropout, skipped scans),
/// after a scan that failed its checks, or when the caller's prediction says its position is
/// uncertain. Stages, each tried when the one before fails:
///  1. a wide search from the prediction: point-to-plane ICP with k-d tree correspondences against
///     the local map's points subsampled at `registration_voxel_size` (the scan's resolution),
///     starting with pairs up to `sigma_factor` × the prediction's uncertainty apart and shrinking
///     with the residual (coarse to fine), then the scan-to-map registration at the tracking
///     threshold;
///  2. global registration against the local map by the paper's Fig. 2 pipeline (Voxel-SIFT
///     keypoints, descriptor matching, RANSAC, keypoint and fine ICP), which ignores the
///     prediction; its result is kept only when it lies within `max_global_offset` of it.
/// A result is accepted when at least `min_fitness` of the registered points found a map
/// partner; otherwise the scan is rejected (valid = false) and the next one tries again.
struct RelocalisationConfig {
  /// A scan more than this long after the last registered one is after a gap: it is
  /// re-localised, and without a prediction from the last registered pose as well as by constant
  /// velocity (s). > 0; about five scan periods.
  double max_gap = 0.5;
  /// Half-width of the wide search as a multiple of the prediction's 1σ displacement of a point
  /// at `typical_range` (position σ + rotation σ × range). > 0.
  double sigma_factor = 3.0;
  /// Range at which a rotation error is turned into a displacement (m). > 0.
  double typical_range = 10.0;
  /// Bounds of the wide search's starting correspondence distance (m). 0 < min ≤ max.
  double min_search_distance = 0.5;
  double max_search_distance = 3.0;
  /// Share of the registered points that must have a map partner within the tracking threshold
  /// for a registration to be accepted. Range [0, 1]; higher → stricter. Outdoors most returns
  /// lie beyond a keyframe map's reach: on the MulRan keyframes (1–6 s apart) 0.2 refused 68 of
  /// 100 scans, 0.1 refuses 43 (ATE 1.4 m).
  double min_fitness = 0.1;
  /// Try the global registration when the wide search fails.
  bool global_registration = true;
  /// A global result farther than this from the prediction is refused (m): in a building's
  /// repeated structure (a row of identical doors) a global match can be a neighbour's. > 0.
  double max_global_offset = 5.0;
};

/// The caller's knowledge of the body's motion for one scan (e.g. the fused INS): the pose at the
/// result's time, the twist over the sweep for de-skewing, and how uncertain the pose is.
struct MotionPrediction {
  SE3 T_world_body;  ///< predicted body pose at Odometry::reference_time(scan)
  /// Body twist [v; ω] (body axes, per second) over the sweep, for de-skewing; empty → the motion
  /// from the last pose to the prediction.
  std::optional<Vector6d> twist_body;
  double position_sigma = 0.0;  ///< m, 1σ of the predicted position (0: as good as tracking)
  double rotation_sigma = 0.0;  ///< rad, 1σ of the predicted attitude
};

/// How a scan was used.
enum class OdometryOutcome {
  kTracked,            ///< registered against the map from the prediction
  kMapInitialised,     ///< the first usable scan: it defines the map (the first keyframe) at the initial pose
  kRelocalised,        ///< registered by the wide search after a gap or a failure
  kRelocalisedGlobal,  ///< registered by the global (Fig. 2) registration
  kTrackedByIcp,       ///< paper mode: registered by the Fig. 2 pipeline's final ICP alone, from the prediction
  kTooFewPoints,       ///< rejected: fewer than min_points returns within the range limits
  kNotAfterPrevious,   ///< rejected: its time is not after the previous scan's
  kFailed,             ///< rejected: no registration passed its checks
};

/// A short name of an outcome ("tracked", "relocalised", ...).
[[nodiscard]] const char* to_string(OdometryOutcome outcome);

/// What each scan is registered to.
enum class OdometryMode {
  kScanToMap,  ///< the local voxel map of the previous scans (scan_to_map.hpp)
  kPaper,      ///< the keyframe scan, by the paper's Fig. 2 pipeline (scan_to_scan.hpp)
};

/// Settings; defaults for a 16-line LiDAR indoors at ground-robot speeds. Each scan: range filter →
/// de-skew (constant velocity, or the given prediction) → subsample at `frame_voxel_size` (what
/// enters the map) and at `registration_voxel_size` (what is registered) → ICP against the local
/// map from the prediction → map update and crop. In the paper's mode: range filter → de-skew →
/// the Fig. 2 pipeline's downsampling → registration to the keyframe from the prediction →
/// keyframe update; of the settings below it uses the range limits, de-skewing, reference
/// fraction, min_points, the covariance settings, icp.degeneracy (the directions held at the
/// prediction) and relocalisation.max_gap (no velocity after a gap), and `scan_to_scan`.
struct OdometryConfig {
  /// Scan-to-map (the default) or the paper's scan-to-keyframe registration.
  OdometryMode mode = OdometryMode::kScanToMap;
  /// Returns closer than this to the LiDAR are dropped (m): the robot itself. ≥ 0.
  double min_range = 0.5;
  /// Returns farther than this are dropped (m). > min_range. Also the lever arm of the adaptive
  /// threshold's rotation term.
  double max_range = 30.0;
  /// Motion compensation of each sweep (deskew.hpp). false → points used as measured.
  bool deskew = true;
  /// The pose refers to scan.time + this fraction of the sweep's span (its largest point time
  /// offset). Range [0, 1]; 0.5, the middle, keeps the constant-velocity loop stable (deskew.hpp).
  double reference_fraction = 0.5;
  /// Subsampling of the de-skewed scan before it enters the map (m). > 0; about half the map voxel.
  double frame_voxel_size = 0.25;
  /// Subsampling of the scan that is registered (m). > 0; larger → faster, less precise.
  double registration_voxel_size = 0.5;
  /// A scan enters the map only when the body has moved at least this far (m) ...
  /// ≥ 0; 0 → every scan. Why a gate: scans from almost the same place lay each LiDAR ring twice a
  /// few cm apart; a plane fitted across the two copies takes its slope from their height
  /// difference (pose error × range) over their spacing (the motion), and the next scan, registered
  /// to that slope, extrapolates the error (with every scan entering the map, a corridor started
  /// from rest gets its pitch 0.03 rad off in the first metre and its height 0.6 m off after 45 m;
  /// with 0.2 m, 0.05 m; 0.1 m is not enough). The sparser young map relies on VoxelMap::nearest
  /// seeking plane support beyond the gate.
  double map_update_distance = 0.2;
  /// ... or turned at least this far (rad) since the last scan that did. ≥ 0.
  double map_update_angle = 0.1;
  /// The local map: voxel size, points per voxel, crop radius around the robot, plane tests.
  VoxelMapConfig map;
  /// The correspondence distance, adapted to the prediction's errors.
  AdaptiveThresholdConfig threshold;
  /// The scan-to-map ICP (kernel, iterations, degeneracy thresholds and handling).
  ScanToMapConfig icp;
  /// Fewer returns than this within the range limits → the scan is rejected (valid = false). ≥ 1.
  std::size_t min_points = 100;
  /// The pose covariance is scale · σ² H⁻¹ (σ² the robust residual variance, H the normal
  /// equations); > 0. ICP's own covariance ignores the map's errors: raise it to be conservative.
  double covariance_scale = 1.0;
  /// Floors added to the covariance's diagonal: position (m) ...
  double min_position_sigma = 0.005;
  /// ... and rotation (rad).
  double min_rotation_sigma = 0.001;
  /// Standard deviation given to the position along a direction where the registration was
  /// degenerate and the prediction was held (m): the odometry knows nothing there. > 0.
  double degenerate_sigma = 1.0;
  /// Re-localisation after a gap or a failed registration.
  RelocalisationConfig relocalisation;
  /// The paper's mode: keyframes and the Fig. 2 pipeline.
  ScanToScanConfig scan_to_scan;
};

/// The odometry's estimate after one scan.
struct OdometryResult {
  Time time = 0.0;   ///< s, the instant the pose refers to (the scan is de-skewed to it)
  SE3 T_world_body;  ///< body pose in the odometry's world frame (= the initial pose's frame)
  Eigen::Vector3d velocity_world = Eigen::Vector3d::Zero();  ///< body velocity, m/s, world axes
  /// Covariance of the pose error, [position (m, world axes); rotation (rad, world axes)].
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  bool valid = false;                                  ///< false: registration failed, the pose is a prediction only
  OdometryOutcome outcome = OdometryOutcome::kFailed;  ///< how the scan was used
  /// velocity_world is the pose difference since the previous scan; false after a gap (a mean
  /// over the gap is no velocity, RelocalisationConfig::max_gap), a failure, and at the first scan.
  bool velocity_valid = false;
  bool degenerate = false;  ///< the registration was poorly constrained in some direction
  /// Smallest / largest eigenvalue of the translation block of the ICP normal equations (the
  /// dimensionless part: rotation eigenvalues are in m²); 0 → unconstrained, 1 → isotropic.
  double degeneracy = 0.0;
  std::string status;    ///< "ok", or why not (details beside `outcome`)
  double seconds = 0.0;  ///< CPU time of this scan

  // Diagnostics.
  registration::Degeneracy degeneracy_detail;  ///< eigenvalues and weakest directions of H / Σw
  int iterations = 0;                          ///< ICP iterations
  std::size_t correspondences = 0;             ///< ICP pairs at the last iteration
  std::size_t planar_correspondences = 0;      ///< of which point-to-plane
  double correspondence_distance = 0.0;        ///< the adaptive threshold used (m)
  std::size_t input_points = 0;                ///< returns within the range limits
  std::size_t registered_points = 0;           ///< points registered after subsampling
  std::size_t map_points = 0;                  ///< points in the local map (paper mode: the keyframe) after this scan
};

/// LiDAR odometry, scan-to-map or in the paper's mode.
class Odometry {
 public:
  /// `T_body_lidar`: the LiDAR's mounting; `T_world_body0`: the pose of the body at the first scan.
  /// Throws fednav::Error when the configuration is out of range.
  explicit Odometry(const OdometryConfig& config = {}, const SE3& T_body_lidar = SE3(),
                    const SE3& T_world_body0 = SE3());
  ~Odometry();
  Odometry(const Odometry&) = delete;
  Odometry& operator=(const Odometry&) = delete;
  Odometry(Odometry&&) noexcept;
  Odometry& operator=(Odometry&&) noexcept;

  /// Processes one scan (points in the LiDAR frame, per-point time offsets). `predicted_T_world_body`
  /// (e.g. from the INS at the result time) replaces the constant-velocity guess when given.
  /// An empty or unusable scan gives a result with valid = false and the reason in status; the
  /// odometry then goes on from the prediction (the map is not updated). The result refers to
  /// reference_time(scan): points are de-skewed to it and the prediction is wanted there.
  /// A scan not later than the previous one is rejected the same way.
  OdometryResult process(const LidarScan& scan, const std::optional<SE3>& predicted_T_world_body = std::nullopt);
  /// The same with the caller's full prediction: its twist de-skews the sweep and its
  /// uncertainty sets the width of a re-localisation's search.
  OdometryResult process(const LidarScan& scan, const MotionPrediction& prediction);

  /// The instant a result for `scan` refers to: scan.time + reference_fraction × the sweep's span
  /// (the span of the previous scans when this one has no points).
  [[nodiscard]] Time reference_time(const LidarScan& scan) const;
  /// The end of the scan's sweep, scan.time + its span as reference_time takes it: sweeps follow
  /// each other, so the next scan's reference time is later.
  [[nodiscard]] Time sweep_end(const LidarScan& scan) const;

  /// The local map's points (world frame); empty in the paper's mode.
  [[nodiscard]] std::vector<Eigen::Vector3d> map_points() const;
  [[nodiscard]] const OdometryConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fednav::lidar
