#pragma once
/// @file
/// People walking through a world: vertical cylinders (a person's shoulder width × height) that
/// walk to and fro along a straight line at constant speed, their position a function of time.
/// The lines are drawn per seed on the free floor: each keeps `clearance` from every obstacle
/// footprint taller than 0.1 m (floor coverings are walked over), so nobody walks through a wall or
/// a desk. Only the LiDAR sees them (the camera renderer resolves pixels on the world's planar
/// faces, which a moving cylinder is not).

#include <fednav/core/time.hpp>
#include <fednav/sim/world.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

namespace fednav::sim {

/// How many people walk, and their size and gait.
struct PeopleConfig {
  bool enabled = true;         ///< false: an empty world
  int count = 3;               ///< people walking at once
  double radius = 0.25;        ///< m: a 0.5 m wide person
  double height = 1.75;        ///< m
  double speed = 1.0;          ///< m/s: an unhurried indoor walk (free walking speed is 1.2–1.4 m/s)
  double min_walk = 4.0;       ///< m: shortest line walked to and fro
  double max_walk = 12.0;      ///< m: longest
  double clearance = 0.15;     ///< m kept between a person's side and any obstacle
  double reflectivity = 0.35;  ///< LiDAR reflectivity of clothing at 905 nm, 0..1
};

/// Where a ray meets a person.
struct PersonHit {
  double distance = 0.0;                              ///< m along the unit direction
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< outward, unit
  int person = -1;
};

/// The people of one run; deterministic per (world, config, seed).
class People {
 public:
  /// Throws fednav::Error when the floor has no room for a walk of `min_walk` metres.
  People(const World& world, const PeopleConfig& config, std::uint64_t seed);

  /// The (x, y) of every person at time t (m); empty when disabled.
  [[nodiscard]] std::vector<Eigen::Vector2d> positions(Time t) const;

  /// The nearest person met by origin + s·direction, s in (0, max_range], with the people at
  /// `at` (from positions()). A ray starting inside a person does not see that person.
  [[nodiscard]] std::optional<PersonHit> intersect(const std::vector<Eigen::Vector2d>& at,
                                                   const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                                   double max_range) const;

  [[nodiscard]] const PeopleConfig& config() const { return config_; }

 private:
  struct Walk {
    Eigen::Vector2d from, to;
    double phase = 0.0;  // m walked at t = 0
  };
  PeopleConfig config_;
  std::vector<Walk> walks_;
};

}  // namespace fednav::sim
