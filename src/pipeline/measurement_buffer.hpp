#pragma once
/// @file
/// The navigator's reorder buffer: measurements keyed by the instant they are processed at (an
/// IMU sample's or image's time, a scan's reference time), released in key order once the newest
/// key seen is `latency` past them. Keys older than the last released one are refused, so the
/// output never goes back in time. Internal to the pipeline module.

#include <fednav/core/sensor_data.hpp>
#include <fednav/core/time.hpp>
#include <fednav/io/odometry_gnss.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <utility>
#include <variant>
#include <vector>

namespace fednav::pipeline {

/// What the buffer holds.
using BufferedMeasurement =
    std::variant<ImuSample, LidarScan, CameraFrame, io::OdometrySample, io::GnssFix, io::ImuOrientation>;

/// One buffered measurement.
struct Buffered {
  Time key = 0.0;
  std::uint64_t sequence = 0;  // arrival order, breaks ties (an IMU sample before a scan at the same key)
  BufferedMeasurement measurement;
};

class MeasurementBuffer {
 public:
  explicit MeasurementBuffer(double latency) : latency_(latency) {}

  /// False when `key` is older than what was already released.
  [[nodiscard]] bool accepts(Time key) const { return !released_ || key >= *released_; }
  /// Buffers a measurement (the caller checked accepts()).
  void push(Time key, BufferedMeasurement measurement);
  /// The next measurement that is due (all of them with `flush`), or nothing.
  [[nodiscard]] std::optional<Buffered> pop(bool flush = false);
  /// The key of the last released measurement.
  [[nodiscard]] std::optional<Time> released() const { return released_; }

 private:
  using Key = std::pair<Time, std::uint64_t>;  // (key, sequence)
  double latency_;
  std::map<Key, BufferedMeasurement> queue_;
  std::optional<Time> newest_;
  std::optional<Time> released_;
  std::uint64_t sequence_ = 0;
};

}  // namespace fednav::pipeline
