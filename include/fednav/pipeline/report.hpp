#pragma once
/// @file
/// The paper's results, reproduced: Tables 2 (zigzag) and 3 (circle) — mean and 95th-percentile
/// horizontal position error of visual odometry alone, LiDAR odometry alone and the federated
/// filter (docs/paper.md §6) — beside ours, Figs. 11–12, the trajectories over the ground truth, and
/// the error of each method over time.

#include <fednav/io/image_png.hpp>
#include <fednav/io/sample_series.hpp>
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

/// Which front ends a table of the paper's rows uses.
enum class FrontEnds {
  kPaper,  ///< the paper's: scan-to-scan Fig. 2 LiDAR odometry (lidar-paper, federated-paper)
  kOurs,   ///< ours: scan-to-map LiDAR odometry (lidar, federated)
};

/// The paper's Tables 2–3 rebuilt with one choice of front ends: its three rows (VO alone, LiDAR
/// alone, federated filter), mean and p95 per path, the printed values beside. The VO is the same
/// direct odometry in both. A method that did not run shows "—".
[[nodiscard]] std::string paper_table(const std::vector<NamedRun>& runs, FrontEnds front_ends);

/// The top view (RGB, `size` × `size`) of the ground truth (thin black line, start a black ring,
/// end a black square) and the trajectories of `methods` that ran (colours of `method_colour`):
/// framed axes in metres at one scale on x and y, ticks, labels, a grid at the ticks, and a legend
/// naming each line. The axes frame the ground truth with a margin; an estimate leaving it is clipped.
[[nodiscard]] io::Image8 plot_trajectories(const io::SampleSeries<NavState>& groundtruth, const RunResult& result,
                                           const std::vector<Method>& methods, int size = 900);

/// The horizontal position error over time (RGB) of each of `methods` that has metrics: error in m
/// (no alignment, the measure of `results_table`) against the time in s since the ground truth's
/// first sample, with ticks, labels and a legend.
[[nodiscard]] io::Image8 plot_errors(const io::SampleSeries<NavState>& groundtruth, const RunResult& result,
                                     const std::vector<Method>& methods, int width = 900, int height = 450);

/// Writes `out_dir/trajectories.png` and, with ground truth, `out_dir/errors.png`, of the paper's
/// three methods and the centralised EKF (every method that ran when none of those did). Returns
/// the files written. Throws FileError.
std::vector<std::string> write_figures(const io::SampleSeries<NavState>& groundtruth, const RunResult& result,
                                       const std::string& out_dir);

/// The RGB colour a method is drawn in.
[[nodiscard]] std::array<std::uint8_t, 3> method_colour(Method method);

}  // namespace fednav::pipeline
