#include <fednav/core/error.hpp>
#include <fednav/io/config_map.hpp>
#include <fednav/io/text_table.hpp>
#include <fednav/sim/path_yaml.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

namespace fednav::sim {
namespace {

void check_range(const io::ConfigMap& m, const std::string& key, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) m.fail(key, fmt::format("must be in [{}, {}], got {}", lo, hi, v));
}

// Where on the described path a place lies: the nearest leg of the waypoints, or the angle on the circle.
std::string place_on_path(const PathSpec& path, const Eigen::Vector2d& xy) {
  if (path.is_circle) {
    const Eigen::Vector2d d = xy - path.center;
    return fmt::format("at {:.0f}° on the circle", std::atan2(d.y(), d.x()) * 180.0 / std::numbers::pi);
  }
  std::size_t best = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < path.waypoints.size(); ++i) {
    const Eigen::Vector2d a = path.waypoints[i], ab = path.waypoints[i + 1] - a;
    const double f = std::clamp((xy - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const double distance = (a + f * ab - xy).norm();
    if (distance < best_distance) {
      best_distance = distance;
      best = i;
    }
  }
  return fmt::format("between waypoints[{}] and waypoints[{}]", best, best + 1);
}

}  // namespace

Route PathSpec::route() const {
  if (is_circle) return Route::circle(center, radius, start_angle_deg * std::numbers::pi / 180.0, laps);
  return Route::polyline(waypoints, corner_radius);
}

PathSpec parse_path(const std::string& text, const std::string& source) {
  io::ConfigMap top = io::ConfigMap::parse(text, source);
  PathSpec p;
  p.source = source;
  top.require("name", p.name);
  const bool has_waypoints = top.has("waypoints"), has_circle = top.has("circle");
  if (has_waypoints == has_circle) top.fail("waypoints", "give exactly one of 'waypoints' and 'circle'");
  if (has_circle) {
    p.is_circle = true;
    io::ConfigMap c = top.child("circle");
    std::vector<double> center;
    c.require("center", center);
    if (center.size() != 2) c.fail("center", "expected [x, y]");
    p.center = {center[0], center[1]};
    c.require("radius", p.radius);
    check_range(c, "radius", p.radius, 0.3, 1e3);
    c.read("start_angle_deg", p.start_angle_deg);
    c.read("laps", p.laps);
    check_range(c, "laps", p.laps, 0.05, 100);
    c.reject_unknown_keys();
  } else {
    std::size_t i = 0;
    for (io::ConfigMap& w : top.children("waypoints")) {
      Eigen::Vector2d xy;
      w.require("x", xy.x());
      w.require("y", xy.y());
      w.reject_unknown_keys();
      if (!p.waypoints.empty() && (xy - p.waypoints.back()).norm() < 1e-3) {
        top.fail("waypoints", "waypoint " + std::to_string(i) + " repeats the one before it");
      }
      p.waypoints.push_back(xy);
      ++i;
    }
    if (p.waypoints.size() < 2) top.fail("waypoints", "needs at least 2 waypoints");
  }
  top.read("corner_radius", p.corner_radius);
  check_range(top, "corner_radius", p.corner_radius, 0.05, 10);
  MotionLimits& l = p.motion.limits;
  top.read("cruise_speed", l.cruise_speed);
  check_range(top, "cruise_speed", l.cruise_speed, 0.05, 0.7);
  top.read("max_acceleration", l.max_acceleration);
  check_range(top, "max_acceleration", l.max_acceleration, 0.01, 2.0);
  top.read("max_yaw_rate", l.max_yaw_rate);
  check_range(top, "max_yaw_rate", l.max_yaw_rate, 0.01, 3.0);
  top.read("standstill", p.motion.standstill);
  check_range(top, "standstill", p.motion.standstill, 5.0, 600.0);
  top.read("body_height", p.motion.body_height);
  check_range(top, "body_height", p.motion.body_height, 0.0, 2.0);
  top.read("unevenness_deg", p.motion.unevenness_deg);
  check_range(top, "unevenness_deg", p.motion.unevenness_deg, 0.0, 5.0);
  top.reject_unknown_keys();
  return p;
}

PathSpec load_path(const std::string& name_or_file) {
  const std::string text = builtin_path_yaml(name_or_file);
  if (!text.empty()) return parse_path(text, "built-in path '" + name_or_file + "'");
  if (!std::filesystem::exists(name_or_file)) {
    throw FileError(name_or_file, "no such path file and not a built-in path (zigzag, circle)");
  }
  return parse_path(io::read_text_file(name_or_file), name_or_file);
}

void check_path_in_world(const PathSpec& path, const GroundTruth& truth, const World& world, const RayCaster& caster,
                         double robot_radius) {
  const std::string where = path.source + ": key '" + path.geometry_key() + "'";
  const double dt = 0.05;
  for (double t = 0.0; t <= truth.duration() + 1e-9; t += dt) {
    const Eigen::Vector3d p = truth.at(t).T_world_body.translation();
    const Eigen::Vector2d xy = p.head<2>();
    if ((xy.array() - robot_radius < world.floor_min.array()).any() ||
        (xy.array() + robot_radius > world.floor_max.array()).any()) {
      throw Error(fmt::format("{}: the path leaves the floor of world '{}' {} at ({:.2f}, {:.2f}), t = {:.1f} s", where,
                              world.name, place_on_path(path, xy), xy.x(), xy.y(), t));
    }
    // A ring of horizontal rays at two heights: anything closer than the robot's radius is a collision.
    for (double z : {0.08, 0.35}) {
      for (int k = 0; k < 16; ++k) {
        const double a = 2 * std::numbers::pi * k / 16;
        const Eigen::Vector3d origin(xy.x(), xy.y(), z);
        const auto hit = caster.intersect(origin, {std::cos(a), std::sin(a), 0.0}, robot_radius);
        if (hit) {
          throw Error(fmt::format("{}: the path runs into an obstacle ({}) {} at ({:.2f}, {:.2f}), t = {:.1f} s", where,
                                  world.materials[static_cast<std::size_t>(hit->material)].name,
                                  place_on_path(path, xy), xy.x(), xy.y(), t));
        }
      }
    }
  }
}

}  // namespace fednav::sim
