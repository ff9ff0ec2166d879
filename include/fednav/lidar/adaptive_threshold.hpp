#pragma once
/// @file
/// The correspondence distance of the scan-to-map ICP, adapted to how wrong the motion prediction
/// has been (the idea of KISS-ICP, Vizzo et al. 2023, §III-C): after each registration the
/// correction Δ = T_predicted⁻¹ T_estimated is turned into the largest displacement it causes to a
/// point within `max_range`, e = θ(Δ) · max_range + ‖t(Δ)‖, and the threshold is 3σ with
/// σ² the mean of e² over the scans where the robot moved. Before the first such scan the initial
/// threshold holds.

#include <fednav/core/se3.hpp>

#include <cstddef>

namespace fednav::lidar {

/// Threshold settings.
struct AdaptiveThresholdConfig {
  /// Distance used until the first informative correction (m). > 0.
  double initial = 1.0;
  /// Corrections are only counted when the robot moved at least this far since the last scan (m):
  /// standing still says nothing about the prediction's error. ≥ 0.
  double min_motion = 0.05;
  /// The threshold is this many σ. > 0.
  double sigma_factor = 3.0;
  /// Floor of the threshold (m): the map's own spacing and noise. ≥ 0.
  double min_threshold = 0.1;
};

class AdaptiveThreshold {
 public:
  /// `max_range`: range of the farthest points (m), which converts a rotation error into a
  /// displacement (the odometry's range limit).
  explicit AdaptiveThreshold(const AdaptiveThresholdConfig& config = {}, double max_range = 30.0)
      : config_(config), max_range_(max_range) {}

  /// Records the correction of one registration; `motion` is how far the robot moved (m).
  void update(const SE3& T_predicted_estimated, double motion);
  /// The correspondence distance for the next registration (m).
  [[nodiscard]] double threshold() const;
  /// Corrections recorded so far.
  [[nodiscard]] std::size_t samples() const { return count_; }

 private:
  AdaptiveThresholdConfig config_;
  double max_range_ = 30.0;
  double sum_squares_ = 0.0;
  std::size_t count_ = 0;
};

}  // namespace fednav::lidar
