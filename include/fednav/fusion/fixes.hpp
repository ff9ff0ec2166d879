#pragma once
/// @file
/// The outputs of the LiDAR odometry and of the visual odometry as the fusion module takes them.
/// The LiDAR and vision modules produce these; tests and benchmarks synthesise them.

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
  /// 3x3 covariance of the velocity's white noise, (m/s)². All zero = the configured noise.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

}  // namespace fednav::fusion
