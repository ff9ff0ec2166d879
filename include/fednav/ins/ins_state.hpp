#pragma once
/// @file
/// The nominal (whole) state of the strapdown INS.
///
/// Frames: nav = ENU local level (nav_frame.hpp); body = the IMU's axes (x forward, y left, z up
/// for the robot; for a recording, the frame the IMU reports in). `R_nav_body` takes body vectors
/// to the navigation frame (the DCM C_b^n of the navigation literature).

#include <fednav/core/nav_state.hpp>
#include <fednav/core/so3.hpp>
#include <fednav/core/time.hpp>

#include <Eigen/Core>

namespace fednav::ins {

/// Attitude, velocity, position and the IMU bias estimates that the INS compensates.
struct InsState {
  Time time = 0.0;                                       ///< s, time of the last integrated sample
  SO3 R_nav_body;                                        ///< attitude, body → nav
  Eigen::Vector3d v_nav = Eigen::Vector3d::Zero();       ///< velocity in nav (ENU), m/s
  Eigen::Vector3d p_nav = Eigen::Vector3d::Zero();       ///< position in nav (ENU), m
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();  ///< accelerometer bias estimate, body axes, m/s²
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();   ///< gyroscope bias estimate, body axes, rad/s
};

/// The INS state as a NavState (pose, velocity; rates and acceleration left zero).
[[nodiscard]] NavState to_nav_state(const InsState& state);
/// An INS state at a NavState's pose and velocity, with zero biases.
[[nodiscard]] InsState from_nav_state(const NavState& nav);

}  // namespace fednav::ins
