#pragma once
/// @file
/// Sensor faults injected on request (`--faults`, docs/design.md): a comma-separated list
/// of `kind:start:duration` (seconds), e.g. `camera-blackout:60:20,lidar-dropout:100:10,imu-gap:30:0.5`.
/// Kinds: `camera-blackout` (black frames), `camera-freeze` (the last good frame repeated),
/// `lidar-dropout` (no scans), `imu-gap` (no IMU or magnetometer samples). Ground truth goes on.

#include <fednav/core/time.hpp>

#include <string>
#include <vector>

namespace fednav::sim {

enum class FaultKind { camera_blackout, camera_freeze, lidar_dropout, imu_gap };

/// One fault interval [start, start + duration).
struct Fault {
  FaultKind kind = FaultKind::camera_blackout;
  double start = 0.0;     ///< s
  double duration = 0.0;  ///< s
};

/// Parses a fault list ("" → none). Throws fednav::Error naming the bad item.
[[nodiscard]] std::vector<Fault> parse_faults(const std::string& list);

/// True when a fault of `kind` covers time t.
[[nodiscard]] bool fault_active(const std::vector<Fault>& faults, FaultKind kind, Time t);

/// The name of a kind as written in a fault list.
[[nodiscard]] std::string fault_name(FaultKind kind);

}  // namespace fednav::sim
