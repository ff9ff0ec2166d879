#pragma once
/// @file
/// A ground robot's planned route: a planar curve of lines and arcs (polylines get rounded
/// corners), driven with a speed profile bounded in speed, acceleration and yaw rate, starting and
/// ending at rest. Its samples at a fixed interval are the control points of the ground-truth
/// B-spline (sim/ground_truth.hpp).

#include <Eigen/Core>

#include <vector>

namespace fednav::sim {

/// Motion limits of the robot (TurtleBot2 / Kobuki figures: 0.7 m/s and 3 rad/s at most; we
/// drive gently, as the paper's experiments did, at 0.2–0.5 m/s).
struct MotionLimits {
  double cruise_speed = 0.4;       ///< m/s on straight stretches
  double max_acceleration = 0.25;  ///< m/s², along and across the path
  double max_yaw_rate = 0.5;       ///< rad/s
};

/// One piece of a route: a line from `start` to `end`, or an arc about `center`.
struct RoutePiece {
  bool is_arc = false;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;       ///< m (arcs)
  double start_angle = 0.0;  ///< rad, of start − center (arcs)
  double sweep = 0.0;        ///< rad, positive counter-clockwise (arcs)
  [[nodiscard]] double length() const;
};

/// A planar route parameterised by arc length.
class Route {
 public:
  /// A polyline with corners rounded to `corner_radius` (less where segments are short).
  /// Throws fednav::Error for fewer than 2 waypoints or repeated consecutive waypoints.
  [[nodiscard]] static Route polyline(const std::vector<Eigen::Vector2d>& waypoints, double corner_radius);
  /// `laps` counter-clockwise turns of a circle, starting at `start_angle` (rad) from the +x axis.
  [[nodiscard]] static Route circle(const Eigen::Vector2d& center, double radius, double start_angle, double laps);

  [[nodiscard]] double length() const { return length_; }
  /// Position at arc length s (clamped to [0, length]).
  [[nodiscard]] Eigen::Vector2d position(double s) const;
  /// Heading (rad, direction of travel) at arc length s.
  [[nodiscard]] double heading(double s) const;
  /// Curvature |1/r| at arc length s (0 on lines).
  [[nodiscard]] double curvature(double s) const;
  [[nodiscard]] const std::vector<RoutePiece>& pieces() const { return pieces_; }

 private:
  [[nodiscard]] std::size_t piece_at(double& s) const;
  std::vector<RoutePiece> pieces_;
  double length_ = 0.0;
};

/// Samples of (x, y, unwrapped yaw) every `dt` seconds while driving the route within the limits,
/// from rest at s = 0 to rest at s = length.
[[nodiscard]] std::vector<Eigen::Vector3d> drive_route(const Route& route, const MotionLimits& limits, double dt);

}  // namespace fednav::sim
