#pragma once
/// @file
/// The navigator's reorder buffer: measurements keyed by the instant they are processed at (an
/// IMU sample's or image's time, a scan's reference time), released in key order once the newest
/// key seen is `latency` past them, or, when the streams are in order, once every expected stream
/// has sent a key at least as new (nothing older can come from it then). Keys older than the last
/// released one are refused, so the output never goes back in time. Internal to the pipeline
/// module.

#include <fednav/core/sensor_data.hpp>
#include <fednav/core/time.hpp>
#include <fednav/io/odometry_gnss.hpp>

#include <cstddef>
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
  /// Releases `latency` after the newest key (any order within it).
  explicit MeasurementBuffer(double latency) : latency_(latency) {}
  /// Also releases a key once every stream flagged in `expected` (indexed by the `stream` of push)
  /// has sent one at least as new: for streams each in key order, whatever their order between
  /// them. A stream that has sent nothing yet holds everything to the latency rule.
  MeasurementBuffer(double latency, std::vector<bool> expected);

  /// False when `key` is older than what was already released.
  [[nodiscard]] bool accepts(Time key) const { return !released_ || key >= *released_; }
  /// Buffers a measurement of `stream` (the caller checked accepts()); the stream sends nothing
  /// keyed before `passed` after it (a scan: the end of its sweep; by default `key`).
  void push(Time key, BufferedMeasurement measurement, std::size_t stream = 0,
            std::optional<Time> passed = std::nullopt);
  /// The next measurement that is due (all of them with `flush`), or nothing.
  [[nodiscard]] std::optional<Buffered> pop(bool flush = false);
  /// The key of the last released measurement.
  [[nodiscard]] std::optional<Time> released() const { return released_; }

 private:
  using Key = std::pair<Time, std::uint64_t>;  // (key, sequence)
  // The newest key every expected stream has passed; nothing when one has sent nothing.
  [[nodiscard]] std::optional<Time> watermark() const;

  double latency_;
  std::vector<bool> expected_;             // per stream; empty: the latency rule alone
  std::vector<std::optional<Time>> last_;  // per stream: the newest time it has passed
  std::map<Key, BufferedMeasurement> queue_;
  std::optional<Time> newest_;
  std::optional<Time> released_;
  std::uint64_t sequence_ = 0;
};

}  // namespace fednav::pipeline
