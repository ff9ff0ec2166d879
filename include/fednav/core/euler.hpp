#pragma once
/// @file
/// Euler angles, one stated convention: intrinsic Z-Y-X (yaw, pitch, roll), as in ROS REP 103 and
/// aerospace practice: R = Rz(yaw) · Ry(pitch) · Rx(roll), body x forward, y left, z up.
/// Pitch is in [−π/2, π/2], yaw and roll in (−π, π]. At pitch = ±π/2 (gimbal lock) roll is set to 0.
///
/// The paper's navigation-grade convention (heading, pitch, roll with the body's y axis forward) is
/// derived inside the fusion module, where its Jacobians are tested.

#include <fednav/core/so3.hpp>

namespace fednav {

/// Yaw, pitch, roll in radians (Z-Y-X intrinsic).
struct EulerZYX {
  double yaw = 0.0;    ///< rotation about z, rad
  double pitch = 0.0;  ///< rotation about the new y, rad
  double roll = 0.0;   ///< rotation about the new x, rad
};

/// The rotation R = Rz(yaw) Ry(pitch) Rx(roll).
[[nodiscard]] SO3 from_euler_zyx(const EulerZYX& angles);
/// The Z-Y-X angles of a rotation.
[[nodiscard]] EulerZYX to_euler_zyx(const SO3& rotation);

/// Wraps an angle to (−π, π].
[[nodiscard]] double wrap_angle(double angle);

}  // namespace fednav
