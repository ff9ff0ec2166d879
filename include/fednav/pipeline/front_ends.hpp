#pragma once
/// @file
/// The sensor front ends over a whole dataset, run once and shared by every fusion method (the
/// filters are loosely coupled: the same fixes go into each, so their comparison is fair).
///
/// LiDAR: the scan-to-map odometry, started at the known initial pose; each result becomes a
/// LidarFix of sub-filter 1 (eqs. 9–13) with its covariance (fusion::lidar_fix_covariance, from the
/// pose covariances of this result and the previous one) and, when flagged degenerate, the
/// registration's weakest translation as the degenerate direction.
///
/// Camera: the monocular VO, whose world frame is the camera at its first frame. Its unknown scale
/// is fixed once, from the path length of a metric reference (the LiDAR odometry, or the free INS
/// when there is no LiDAR) over the first seconds of motion after initialisation; sub-filter 2
/// then estimates the remaining scale error δk (eqs. 14–17). Each VisualFix is the camera's
/// velocity over `velocity_span` frames taken to the body origin, v_b = R_bc v_c − ω_b × t_bc, in
/// body axes, stamped at the middle of the span. Spans do not overlap, yet the fixes' errors are
/// correlated in time (the VO's scale and depths drift: lag-1 autocorrelation 0.5–0.9 on the
/// simulated office, docs/pipeline.md), which sub-filter 2 models only through its scale states.

#include <fednav/core/se3.hpp>
#include <fednav/core/trajectory.hpp>
#include <fednav/fusion/fixes.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/lidar/odometry.hpp>
#include <fednav/vision/visual_odometry.hpp>

#include <functional>
#include <string>
#include <vector>

namespace fednav::pipeline {

/// Progress of a long stage: fraction done in [0, 1].
using Progress = std::function<void(double)>;

/// The LiDAR odometry's output over a dataset.
struct LidarRun {
  std::vector<lidar::OdometryResult> results;  ///< one per scan
  std::vector<fusion::LidarFix> fixes;         ///< the valid results, as sub-filter 1 takes them
  Trajectory trajectory;                       ///< body poses of the valid results (nav frame)
  std::size_t degenerate = 0;                  ///< results flagged degenerate
  double seconds = 0.0;                        ///< CPU time of the odometry (without file reading)
};

/// Runs the odometry over every scan of the dataset, from the body pose `T_nav_body0`.
[[nodiscard]] LidarRun run_lidar(const io::Dataset& dataset, const lidar::OdometryConfig& config,
                                 const SE3& T_nav_body0, const Progress& progress = nullptr);

/// Settings of the visual front end.
struct VisualFrontEndConfig {
  double min_scale_path = 0.5;    ///< m of reference path over which a VO segment's scale is fixed
  int velocity_span = 3;          ///< frames per velocity fix (30 Hz camera → 10 Hz fixes)
  /// Give the VO the camera's rotation since the previous frame from the gyro (imu0, integrated
  /// between the frame times): the direct VO holds its rotation to it, which keeps its scale
  /// (vision/direct_odometry.hpp, rotation_prior_sigma). The VO's translation stays its own.
  bool gyro_rotation_prior = true;
};

/// The VO's output over a dataset.
struct VisualRun {
  std::string method;                         ///< "direct" or "orb"
  std::vector<vision::FrameResult> frames;    ///< one per image
  double scale = 1.0;                         ///< metres per VO unit (from the reference)
  bool scale_known = false;                   ///< the reference covered min_scale_path
  std::vector<fusion::VisualFix> fixes;       ///< body-axis velocities, as sub-filter 2 takes them
  Trajectory trajectory;                      ///< body poses from the VO alone, scaled, nav frame
  std::size_t tracked = 0;                    ///< frames with tracking_ok
  double seconds = 0.0;                       ///< CPU time of the VO
};

/// Runs `odometry` over every image. `T_nav_body0` is the body pose at the first image;
/// `reference` (nav-frame body poses, metric) fixes the scale.
[[nodiscard]] VisualRun run_visual(const io::Dataset& dataset, vision::VisualOdometry& odometry,
                                   const SE3& T_nav_body0, const Trajectory& reference,
                                   const VisualFrontEndConfig& config = {}, const Progress& progress = nullptr);

/// The camera model of a dataset's cam0 (throws fednav::Error when it has none).
[[nodiscard]] vision::PinholeCamera camera_model(const io::Dataset& dataset);

}  // namespace fednav::pipeline
