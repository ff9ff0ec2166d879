#pragma once
/// @file
/// Measurements that datasets carry beside the IMU / LiDAR / camera stream (ROS bags today,
/// docs/io.md "ROS 1 bags"): wheel (or any) odometry, satellite position fixes and the IMU's own
/// orientation. Plain data.

#include <fednav/core/se3.hpp>
#include <fednav/core/time.hpp>

#include <Eigen/Core>

#include <cstdint>

namespace fednav::io {

/// One odometry message (nav_msgs/Odometry): the pose of the child frame (the robot's base) in the
/// odometry frame, and its twist in the child frame, as ROS defines them (REP 105).
struct OdometrySample {
  Time time = 0.0;                                             ///< s, header stamp
  SE3 T_odom_child;                                            ///< pose of the child frame in the odometry frame
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   ///< m/s, child frame
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< rad/s, child frame
  /// Covariance of (x, y, z, roll, pitch, yaw) as the message gives it (m², rad²; row-major 6x6).
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  /// Covariance of (vx, vy, vz, wx, wy, wz) (m²/s², rad²/s²).
  Eigen::Matrix<double, 6, 6> twist_covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

/// One satellite-navigation fix (sensor_msgs/NavSatFix).
struct GnssFix {
  /// sensor_msgs/NavSatStatus: -1 no fix, 0 fix, 1 satellite augmentation (SBAS), 2 ground augmentation.
  enum class Status : std::int8_t { no_fix = -1, fix = 0, sbas_fix = 1, gbas_fix = 2 };
  /// How much of `position_covariance` the receiver knows.
  enum class CovarianceType : std::uint8_t { unknown = 0, approximated = 1, diagonal_known = 2, known = 3 };

  Time time = 0.0;             ///< s, header stamp
  double latitude_deg = 0.0;   ///< WGS 84, + north
  double longitude_deg = 0.0;  ///< WGS 84, + east
  double altitude_m = 0.0;     ///< m above the WGS 84 ellipsoid
  Status status = Status::fix;
  /// Position covariance in the local east-north-up frame, m².
  Eigen::Matrix3d position_covariance = Eigen::Matrix3d::Zero();
  CovarianceType covariance_type = CovarianceType::unknown;
};

/// The orientation an IMU reports itself (sensor_msgs/Imu orientation of an AHRS): the IMU frame
/// in the AHRS's own reference frame (its z axis up, its heading reference the device's).
struct ImuOrientation {
  Time time = 0.0;  ///< s, header stamp
  SO3 R_ref_imu;    ///< IMU → reference
  /// Covariance of the rotation error about the reference axes (rad²), as the message gives it;
  /// zero when the message gives none.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

}  // namespace fednav::io
