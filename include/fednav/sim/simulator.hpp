#pragma once
/// @file
/// One simulation run: world + path + sensors + seed → a dataset folder in the fednav layout
/// (docs/design.md) plus preview pictures in `OUT/preview/` (map.png with the path,
/// camera.png, lidar_bev.png). The same configuration and seed give the same bytes.

#include <fednav/sim/faults.hpp>
#include <fednav/sim/people.hpp>
#include <fednav/sim/sensor_suite.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace fednav::sim {

/// What to simulate.
struct SimulationConfig {
  std::string world = "office";  ///< built-in name or world YAML file
  std::string path = "zigzag";   ///< built-in name (zigzag, circle) or path YAML file
  std::uint64_t seed = 1;
  std::optional<double> duration;  ///< s; default: the whole path; must not exceed it
  std::vector<Fault> faults;
  SensorSuite sensors = default_sensor_suite();
  PeopleConfig people;   ///< people walking through the world (seen by the LiDAR)
  bool pictures = true;  ///< write OUT/preview/*.png
};

/// What a run produced.
struct SimulationResult {
  std::string out;
  double duration = 0.0;  ///< simulated seconds
  std::size_t imu = 0, mag = 0, lidar = 0, camera = 0, groundtruth = 0;
  double seconds_imu = 0.0, seconds_lidar = 0.0, seconds_camera = 0.0;  ///< wall-clock time per sensor
  double seconds_total = 0.0;  ///< wall-clock time of the whole run, file writing included
};

/// Runs a simulation and writes the dataset to `out_dir`. `progress` (optional) is called with the
/// fraction done. Throws fednav::Error for a bad world, path, duration or output folder.
SimulationResult simulate(const SimulationConfig& config, const std::string& out_dir,
                          const std::function<void(double)>& progress = {});

}  // namespace fednav::sim
