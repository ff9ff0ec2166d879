#pragma once
/// @file
/// Robot paths from YAML, and the built-in `zigzag` and `circle` of the paper's experiments
/// (also in configs/paths/*.yaml). Layout (all keys but one of waypoints / circle optional):
///
///     name: zigzag
///     waypoints: [{x: 4, y: 4}, {x: 8, y: 7.5}, ...]     # m, a polyline with rounded corners
///     circle: {center: [32, 5], radius: 2.5, start_angle_deg: -90, laps: 1}   # instead of waypoints
///     corner_radius: 0.6        # m
///     cruise_speed: 0.4         # m/s, 0.05..0.7 (TurtleBot2)
///     max_acceleration: 0.25    # m/s²
///     max_yaw_rate: 0.5         # rad/s
///     standstill: 6             # s at rest at start and end, ≥ 5
///     body_height: 0.1          # m
///     unevenness_deg: 0.3       # pitch/roll amplitude of the floor

#include <fednav/sim/ground_truth.hpp>
#include <fednav/sim/plan.hpp>
#include <fednav/sim/ray_caster.hpp>
#include <fednav/sim/world.hpp>

#include <string>
#include <vector>

namespace fednav::sim {

/// A parsed path description.
struct PathSpec {
  std::string name;
  std::string source;  ///< the file (or "built-in path 'x'") it came from, for errors
  bool is_circle = false;
  std::vector<Eigen::Vector2d> waypoints;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  double radius = 0.0;
  double start_angle_deg = -90.0;
  double laps = 1.0;
  double corner_radius = 0.6;
  GroundTruthConfig motion;
  /// The route it describes.
  [[nodiscard]] Route route() const;
  /// The key the geometry came from ("waypoints" or "circle"), for errors.
  [[nodiscard]] std::string geometry_key() const { return is_circle ? "circle" : "waypoints"; }
};

/// Parses path YAML text; `source` names it in errors.
[[nodiscard]] PathSpec parse_path(const std::string& text, const std::string& source);
/// A built-in path by name (`zigzag`, `circle`) or a path file.
[[nodiscard]] PathSpec load_path(const std::string& name_or_file);
/// The YAML text of a built-in path; empty when not built in.
[[nodiscard]] std::string builtin_path_yaml(const std::string& name);

/// Checks that the robot (a disc of `robot_radius` m) stays on the floor and clear of every
/// obstacle along the ground truth; throws fednav::Error naming the path's source, its geometry
/// key, the leg between two waypoints (or the angle on the circle), the time and the place.
void check_path_in_world(const PathSpec& path, const GroundTruth& truth, const World& world, const RayCaster& caster,
                         double robot_radius = 0.18);

}  // namespace fednav::sim
