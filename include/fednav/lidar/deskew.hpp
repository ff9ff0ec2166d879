#pragma once
/// @file
/// Motion compensation ("de-skewing") of a spinning LiDAR sweep: each point was measured at its own
/// time during the sweep, from a moving sensor. With the body moving at a constant twist ξ (body
/// axes, per second) over the sweep, T_body(t0 + τr)⁻¹ T_body(t0 + τ) = exp((τ − τr) ξ), so a point p
/// taken at offset τ is, in the body frame at the reference offset τr,
///
///     p_body(t0 + τr) = exp((τ − τr) ξ) · T_body_lidar · p.
///
/// The odometry takes τr at the middle of the sweep: a velocity error ε then displaces the points
/// symmetrically and does not bias the registered pose to first order. (At the sweep's start, the
/// pose error −ε·T/2 feeds the next velocity estimate with gain −1/2 and the constant-velocity loop
/// oscillates without damping; at the end it is damped, at the middle it vanishes.)

#include <fednav/core/se3.hpp>

#include <Eigen/Core>

#include <vector>

namespace fednav::lidar {

/// The constant twist (body axes, [v; ω] per second) that takes T_world_a to T_world_b in `dt` seconds:
/// log(T_world_a⁻¹ T_world_b) / dt. dt ≤ 0 → zero.
[[nodiscard]] Vector6d body_twist(const SE3& T_world_a, const SE3& T_world_b, double dt);

/// The points of one sweep (LiDAR frame, time offsets in s) in the body frame at the offset
/// `reference_time` (s), moved by `twist_body` as above. A zero twist only applies the mounting.
/// Throws fednav::Error when the sizes differ.
[[nodiscard]] std::vector<Eigen::Vector3d> deskew(const std::vector<Eigen::Vector3d>& points_lidar,
                                                  const std::vector<double>& times, const SE3& T_body_lidar,
                                                  const Vector6d& twist_body, double reference_time = 0.0);

}  // namespace fednav::lidar
