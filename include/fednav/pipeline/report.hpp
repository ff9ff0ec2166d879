#pragma once
/// @file
/// The paper's results, reproduced: Tables 2 (zigzag) and 3 (circle) — mean and 95th-percentile
/// horizontal position error of visual odometry alone, LiDAR odometry alone and the federated
/// filter (docs/paper.md §6) — beside ours, and Figs. 11–12, the trajectories over the ground truth.

#include <fednav/io/image_png.hpp>
#include <fednav/pipeline/run.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace fednav::pipeline {

/// One path's run, named as in the paper ("zigzag", "circle").
struct NamedRun {
  std::string path;
  const RunResult* result = nullptr;
};

/// A Markdown table: one row per method that ran, mean and p95 per path; the paper's printed
/// values (Tables 2–3) beside the three methods it reports.
[[nodiscard]] std::string results_table(const std::vector<NamedRun>& runs);

/// A top-down plot (RGB) of the ground truth (black) and the trajectories of `methods` (colours of
/// `method_colour`), start marked by a green disc and end by a blue square, 1 m grid.
[[nodiscard]] io::Image8 plot_trajectories(const std::vector<NavState>& groundtruth, const RunResult& result,
                                           const std::vector<Method>& methods, int size = 900);

/// The RGB colour a method is drawn in, and its name ("red", ...) for legends in text.
[[nodiscard]] std::array<std::uint8_t, 3> method_colour(Method method);
[[nodiscard]] std::string method_colour_name(Method method);

}  // namespace fednav::pipeline
