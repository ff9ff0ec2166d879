#pragma once
/// @file
/// The outputs of the LiDAR odometry, the visual odometry, a wheel odometry and a satellite
/// receiver, and an IMU's own attitude, as the fusion module takes them. The LiDAR and vision
/// modules and the pipeline (navigator.hpp) produce these; tests and benchmarks synthesise them.

#include <fednav/core/so3.hpp>
#include <fednav/core/time.hpp>

#include <Eigen/Core>

namespace fednav::fusion {

/// One LiDAR-odometry output: pose and velocity of the body in the navigation frame (the odometry's
/// map frame, aligned with nav at start). Input of sub-filter 1 (eqs. 9–13).
struct LidarFix {
  Time time = 0.0;                                  ///< s, the scan's time
  Eigen::Vector3d p_nav = Eigen::Vector3d::Zero();  ///< body position, m (ENU)
  Eigen::Vector3d v_nav = Eigen::Vector3d::Zero();  ///< body velocity, m/s (ENU)
  SO3 R_nav_body;                                   ///< body attitude, body → nav
  /// 9x9 covariance of the white part of the errors, ordered [p(3) m, v(3) m/s, yaw, pitch, roll
  /// (Z-Y-X Euler, rad)]. All zero = "not given": the filter's configured noise is used.
  Eigen::Matrix<double, 9, 9> covariance = Eigen::Matrix<double, 9, 9>::Zero();
  bool degenerate = false;  ///< the registration flagged a degenerate geometry (corridor, open space)
  /// Unit vector (nav axes) along which a degenerate registration is unconstrained (a corridor's
  /// axis); zero = not known (every horizontal direction is treated as unconstrained).
  Eigen::Vector3d degenerate_direction = Eigen::Vector3d::Zero();
};

/// The frame a visual-odometry velocity is expressed in.
enum class VelocityFrame {
  kBody,  ///< body axes: the filter rotates it with the INS attitude (eq. 16)
  kNav,   ///< navigation axes (the VO's world frame aligned with nav)
};

/// One visual-odometry output: a velocity known up to the monocular scale. Input of sub-filter 2
/// (eqs. 14–17); the scale error is a state of the filter.
struct VisualFix {
  Time time = 0.0;                                     ///< s, the frame's time
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< m/s up to scale: (1 + δk) · v_true
  VelocityFrame frame = VelocityFrame::kBody;          ///< axes of `velocity`
  bool tracking_ok = true;                             ///< false while the VO has lost tracking
  /// The VO segment (a run with one scale of its own) the fix belongs to. A new one restarts
  /// sub-filter 2's scale states and its scale test: the old segment's scale error says nothing
  /// of the new one's.
  int segment = 0;
  /// 3x3 covariance of the velocity's white noise, (m/s)². All zero = the configured noise.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// One wheel-odometry output (nav_msgs/Odometry's twist), already moved to the IMU: the velocity
/// of the body origin in body axes, v_b = R_bo v_o − ω_b × t_bo (pipeline/navigator.cpp), known
/// up to the odometer's scale (1 + δs) and the mounting yaw δψ_m about `up_body`. Input of
/// sub-filter 3 (docs/fusion.md, "Wheel odometry").
struct OdometryFix {
  Time time = 0.0;                                     ///< s, the message's time
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< m/s, body axes
  /// The odometry frame's z axis (the wheel base's up) in body axes: the axis of the mounting-yaw
  /// error. Unit length.
  Eigen::Vector3d up_body = Eigen::Vector3d::UnitZ();
  /// 3x3 covariance of the velocity's white noise in body axes, (m/s)². All zero = the configured
  /// noise.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// One satellite position fix in the navigation frame: the receiver's local east-north-up
/// position turned by the frame yaw α₀ between that ENU frame and the navigation frame, and moved
/// to the navigation origin (pipeline/navigator.cpp, "GNSS frame"). Input of sub-filter 4.
struct GnssPositionFix {
  Time time = 0.0;                                  ///< s, the fix's time
  Eigen::Vector3d p_nav = Eigen::Vector3d::Zero();  ///< antenna position, m
  /// Antenna position relative to the point where the frames were tied (nav axes, m): the lever of
  /// a residual frame-yaw error δα, whose effect is δα [ẑ×] d.
  Eigen::Vector3d from_origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d lever_arm_body = Eigen::Vector3d::Zero();  ///< antenna in body axes, m
  /// 3x3 covariance of the fix in nav axes, m². All zero = the configured noise.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// An attitude given by the IMU itself (sensor_msgs/Imu orientation of an AHRS), in the
/// navigation frame. A measurement of the common states (FederatedNavigator::add_attitude).
struct AttitudeFix {
  Time time = 0.0;  ///< s
  SO3 R_nav_body;   ///< body → nav
  /// 3x3 covariance of the attitude error (nav axes, rad²). All zero = the configured noise.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

}  // namespace fednav::fusion
