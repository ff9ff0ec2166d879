#pragma once
/// @file
/// Where every method starts: the robot stands still at a known pose (docs/design.md: errors are
/// measured with no alignment because the start is known). Static alignment levels the INS and
/// estimates the gyro bias on the first still interval; the heading and position come from the
/// ground truth's first pose when the dataset has one (the known start), otherwise from the
/// magnetometer (heading) and the origin. A dataset without an IMU starts at its first scan or image.

#include <fednav/core/nav_state.hpp>
#include <fednav/core/time.hpp>
#include <fednav/ins/alignment.hpp>
#include <fednav/ins/ins_state.hpp>
#include <fednav/io/dataset.hpp>

#include <optional>
#include <string>
#include <vector>

namespace fednav::pipeline {

/// The start of every method.
struct InitialState {
  ins::InsState state;             ///< at the end of the still window (v = 0)
  ins::TimeInterval still_window;  ///< the interval the levelling used
  std::string heading_source;      ///< "groundtruth", "magnetometer" or "none (yaw 0)"
  std::string position_source;     ///< "groundtruth" or "origin"
};

/// Aligns on the dataset's IMU. Without an IMU, the start is the ground truth's pose (else the
/// origin, yaw 0) just before the first scan or image. Throws fednav::Error (naming the dataset
/// folder) when it has an IMU but no still interval to level on, or no sensor data at all.
[[nodiscard]] InitialState initial_state(const io::Dataset& dataset, const ins::StillDetectorConfig& still = {});

/// The state at `t` interpolated between the two of `states` (time-ordered) around it: pose on SE(3),
/// velocity linearly; nothing outside their span.
[[nodiscard]] std::optional<NavState> state_at(const std::vector<NavState>& states, Time t);

/// Interpolated ground-truth pose at `t` (nothing outside its span or without ground truth).
[[nodiscard]] std::optional<NavState> groundtruth_at(const io::Dataset& dataset, Time t);

}  // namespace fednav::pipeline
