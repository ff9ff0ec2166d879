#pragma once
/// @file
/// The inertial methods over a dataset's IMU: the free-inertial INS, and the federated navigator
/// (any main-filter mode, or the centralised EKF) fed with the front ends' fixes, each fix at its
/// own time in the merged stream.

#include <fednav/core/trajectory.hpp>
#include <fednav/fusion/federated_navigator.hpp>
#include <fednav/fusion/fixes.hpp>
#include <fednav/ins/ins_state.hpp>
#include <fednav/io/dataset.hpp>

#include <string>
#include <vector>

namespace fednav::pipeline {

/// The navigator's settings for a dataset: the IMU's rate, gravity and noise figures from its
/// sensors.yaml (the defaults' MPU-9250 figures when it gives none), the 12-state ground-robot
/// model, the given main-filter mode.
[[nodiscard]] fusion::NavigatorConfig navigator_config(const io::Dataset& dataset, fusion::MainFilterMode mode);

/// The trajectory of one inertial method, decimated to `output_rate`.
struct FilterRun {
  Trajectory trajectory;
  fusion::NavigatorStats stats;       ///< counters (navigator runs only)
  std::array<std::size_t, 2> excluded_fixes{};  ///< fixes the fault detection kept out, [LiDAR, VO]
  double scale_error = 0.0;           ///< final δk estimate (navigator runs with VO)
  double seconds = 0.0;               ///< CPU time
};

/// Free-inertial strapdown from `initial` over the IMU samples after it (no aiding).
[[nodiscard]] FilterRun run_free_ins(const io::Dataset& dataset, const ins::InsState& initial,
                                     double output_rate = 20.0);

/// The navigator from `initial` over the IMU samples after it, with the given fixes (either list
/// may be empty).
[[nodiscard]] FilterRun run_navigator(const io::Dataset& dataset, const fusion::NavigatorConfig& config,
                                      const ins::InsState& initial, const std::vector<fusion::LidarFix>& lidar,
                                      const std::vector<fusion::VisualFix>& visual, double output_rate = 20.0);

}  // namespace fednav::pipeline
