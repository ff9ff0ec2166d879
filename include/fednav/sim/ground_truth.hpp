#pragma once
/// @file
/// The ground-truth motion of the simulated robot: x, y and yaw follow a quintic uniform B-spline in
/// time (sim/bspline.hpp), z is the constant height of the body (IMU) frame, and pitch and roll
/// come from a smooth floor unevenness field of the position. Every quantity is differentiated
/// analytically, so pose, velocity, acceleration and body rate are exactly consistent:
///
///     R_world_body = Rz(yaw) Ry(pitch) Rx(roll)                (core/euler.hpp)
///     ω_body = [ṙ − ẏ sin p,  ṗ cos r + ẏ cos p sin r,  ẏ cos p cos r − ṗ sin r]
///
/// (r roll, p pitch, y yaw; the standard Z-Y-X kinematic relation).

#include <fednav/core/nav_state.hpp>
#include <fednav/sim/bspline.hpp>
#include <fednav/sim/plan.hpp>

namespace fednav::sim {

/// How the ground truth is built from a route.
struct GroundTruthConfig {
  MotionLimits limits;
  double standstill = 6.0;      ///< s at rest at the start and at the end (static alignment needs ≥ 5)
  double body_height = 0.10;    ///< m, z of the body (IMU) frame above the floor
  double unevenness_deg = 0.3;  ///< amplitude of pitch and roll from the floor, deg
  double knot_spacing = 0.2;    ///< s between B-spline control points
};

/// The robot's motion over [0, duration()].
class GroundTruth {
 public:
  /// Drives `route` within the limits, at rest for `standstill` seconds at both ends.
  GroundTruth(const Route& route, const GroundTruthConfig& config);

  /// The full state at t (clamped to [0, duration]): pose, world velocity and acceleration, body rate.
  [[nodiscard]] NavState at(Time t) const;
  [[nodiscard]] Time duration() const { return spline_.t_end(); }

 private:
  UniformBSpline spline_;  // (x, y, yaw)
  GroundTruthConfig config_;
};

}  // namespace fednav::sim
