#pragma once
/// @file
/// The LiDAR front end of the navigator: the LiDAR odometry (scan-to-map, or the paper's
/// scan-to-keyframe Fig. 2 registration, by its mode) and the conversion of each
/// registered scan into sub-filter 1's fix (eqs. 9–13) with its covariance. Internal to the
/// pipeline module.

#include <fednav/core/se3.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/fusion/fixes.hpp>
#include <fednav/lidar/odometry.hpp>

#include <Eigen/Core>

#include <optional>

namespace fednav::pipeline {

/// What one scan gave.
struct LidarStep {
  lidar::OdometryResult result;
  std::optional<fusion::LidarFix> fix;  ///< when registered
};

class LidarFrontEnd {
 public:
  /// `T_nav_body0`: the body pose at start, where the odometry's map frame is laid (= nav).
  LidarFrontEnd(const lidar::OdometryConfig& config, const SE3& T_body_lidar, const SE3& T_nav_body0);

  /// The instant the result for `scan` will refer to.
  [[nodiscard]] Time reference_time(const LidarScan& scan) const { return odometry_.reference_time(scan); }
  [[nodiscard]] Time sweep_end(const LidarScan& scan) const { return odometry_.sweep_end(scan); }
  /// Registers one scan, from `prediction` when given (else the odometry's constant velocity).
  LidarStep process(const LidarScan& scan, const std::optional<lidar::MotionPrediction>& prediction);

  [[nodiscard]] const lidar::Odometry& odometry() const { return odometry_; }

 private:
  // The fix of a registered result; its velocity rows carry no information when the odometry's
  // velocity is not valid (after a gap the pose difference is a mean over the gap).
  [[nodiscard]] fusion::LidarFix make_fix(const lidar::OdometryResult& r) const;

  lidar::Odometry odometry_;
  std::optional<Eigen::Matrix3d> previous_position_covariance_;
  Time previous_time_ = 0.0;
};

}  // namespace fednav::pipeline
