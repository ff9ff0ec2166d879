#pragma once
/// @file
/// A full kinematic state of the body: what ground truth provides and what the INS propagates.

#include <fednav/core/se3.hpp>
#include <fednav/core/time.hpp>

#include <Eigen/Core>

namespace fednav {

/// Pose, velocity and (when known) body rates and acceleration at one time.
struct NavState {
  Time time = 0.0;                                    ///< s
  SE3 T_world_body;                                   ///< pose of the body in the world (navigation) frame
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();  ///< velocity in the world frame, m/s
  Eigen::Vector3d angular_velocity_body = Eigen::Vector3d::Zero();  ///< ω of body w.r.t. world, in body axes, rad/s
  Eigen::Vector3d acceleration_world = Eigen::Vector3d::Zero();  ///< kinematic acceleration in the world frame, m/s²
};

}  // namespace fednav
