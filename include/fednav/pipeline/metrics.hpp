#pragma once
/// @file
/// The error figures of `fednav run` (docs/design.md): horizontal position error against the ground
/// truth with no alignment (the robot starts at a known pose), the paper's Tables 2–3 measure, and
/// the ATE after SE(3) alignment (Sim(3) for monocular VO alone), as evo computes it.

#include <fednav/core/nav_state.hpp>
#include <fednav/core/trajectory.hpp>
#include <fednav/eval/statistics.hpp>
#include <fednav/io/sample_series.hpp>

#include <optional>
#include <string>
#include <vector>

namespace fednav::pipeline {

/// Error figures of one method.
struct MethodMetrics {
  eval::ErrorStatistics horizontal;          ///< |Δ(x, y)|, m, no alignment
  std::optional<eval::ErrorStatistics> ate;  ///< translation ATE, m, after `ate_alignment`
  std::string ate_alignment;                 ///< "se3" or "sim3"
  std::string ate_note;                      ///< why there is no ATE (e.g. a degenerate alignment)
  double coverage = 0.0;                     ///< share of the ground truth's time span the estimate covers
  double final_horizontal = 0.0;             ///< horizontal error at the last evaluated instant, m
};

/// Compares `estimate` with the ground truth at the ground truth's times, decimated to
/// `rate` (Hz), inside the estimate's time span (interpolated on SE(3)). Throws fednav::Error when
/// they share fewer than 3 instants.
[[nodiscard]] MethodMetrics compute_metrics(const std::vector<NavState>& groundtruth, const Trajectory& estimate,
                                            bool sim3, double rate = 10.0);
/// The same, walking a ground-truth series once (holding only the compared instants).
[[nodiscard]] MethodMetrics compute_metrics(const io::SampleSeries<NavState>& groundtruth, const Trajectory& estimate,
                                            bool sim3, double rate = 10.0);

/// The horizontal errors themselves, at the same instants (for plots): pairs (t, error).
[[nodiscard]] std::vector<std::pair<Time, double>> horizontal_errors(const std::vector<NavState>& groundtruth,
                                                                     const Trajectory& estimate, double rate = 10.0);
/// The same, walking a ground-truth series once.
[[nodiscard]] std::vector<std::pair<Time, double>> horizontal_errors(const io::SampleSeries<NavState>& groundtruth,
                                                                     const Trajectory& estimate, double rate = 10.0);

}  // namespace fednav::pipeline
