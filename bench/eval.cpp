// Cost of one `fednav eval` computation on a 20k-pose pair: association, Sim(3) alignment, ATE and
// RPE, against evo's association algorithm done the way evo does it (for every pose, argmin over all
// timestamps of the other trajectory: O(n·m)), run in the same process.
// Data: TUM fr2/desk ground truth (20957 poses) as reference; the estimate is the same poses 3 ms
// later with a 1 cm / 0.5° perturbation.
//   build/bench/bench_eval [--data DIR]   (DIR: the shared recordings, ../shared/data by default)
#include <fednav/core/so3.hpp>
#include <fednav/eval/evaluate.hpp>
#include <fednav/io/trajectory_io.hpp>

#include <CLI/CLI.hpp>

#include "bench_common.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

template <class F>
double median_ms(int repeats, F&& f) {
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    const auto start = Clock::now();
    f();
    times.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
  }
  return fednav::upper_median(std::move(times), 0.0);
}

/// evo's sync.matching_time_indices: argmin over every timestamp for each pose.
std::size_t brute_force_matches(const std::vector<fednav::eval::TimedPose>& longer,
                                const std::vector<fednav::eval::TimedPose>& shorter, double max_dt) {
  std::size_t matches = 0;
  for (const auto& s : shorter) {
    std::size_t best = 0;
    for (std::size_t j = 1; j < longer.size(); ++j) {
      if (std::abs(longer[j].time - s.time) < std::abs(longer[best].time - s.time)) best = j;
    }
    matches += std::abs(longer[best].time - s.time) <= max_dt ? 1 : 0;
  }
  return matches;
}

// The estimate: the reference 3 ms later with a 1 cm / 0.5° perturbation.
std::vector<fednav::eval::TimedPose> perturbed(const std::vector<fednav::eval::TimedPose>& ref) {
  using namespace fednav;
  std::vector<eval::TimedPose> est = ref;
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (auto& p : est) {
    p.time += 0.003;
    p.T_world_body.translation() += 0.01 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    p.T_world_body.linear() =
        p.T_world_body.linear() * SO3::exp(0.0087 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng))).matrix();
  }
  return est;
}

void bench_evaluation(const std::string& path) {
  using namespace fednav;
  const auto ref = eval::timed_poses(io::read_tum_poses(path, io::TimeOrder::non_decreasing));
  const std::vector<eval::TimedPose> est = perturbed(ref);
  eval::EvaluationConfig config;
  config.alignment = eval::Alignment::sim3;
  eval::EvaluationResult result;
  const double ours = median_ms(11, [&] { result = eval::evaluate(ref, est, config); });
  config.rpe = {1.0, eval::DeltaUnit::metres};
  const double ours_metres = median_ms(11, [&] { (void)eval::evaluate(ref, est, config); });
  const double association = median_ms(11, [&] { (void)eval::associate_by_time(ref, est); });
  std::size_t brute = 0;
  const double evo_way = median_ms(1, [&] { brute = brute_force_matches(ref, est, 0.01); });
  std::printf("poses: reference %zu, estimate %zu, matched %zu (brute force: %zu)\n", ref.size(), est.size(),
              result.matched, brute);
  std::printf("evaluate (associate + Sim(3) + ATE + RPE 1 frame): %.2f ms median of 11\n", ours);
  std::printf("evaluate with RPE delta 1 m:                        %.2f ms median of 11\n", ours_metres);
  std::printf("association alone (sorted merge):                    %.2f ms median of 11\n", association);
  std::printf("association evo's way (argmin over all, O(n m)):    %.1f ms, 1 run; ratio %.0fx\n", evo_way,
              evo_way / association);
  std::printf("ATE rmse %.4f m, RPE trans rmse %.4f m, RPE rot rmse %.3f deg\n", result.ate.translation.rmse,
              result.rpe.translation.rmse, result.rpe.rotation_deg.rmse);
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = fednav::bench::shared_data_dir();
  CLI::App app{"Cost of one fednav eval computation on a 20k-pose pair, against evo's association"};
  app.add_option("--data", data, "the shared recordings (trajectories/...)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  const std::string path = data + "/trajectories/fr2_desk_groundtruth.txt";
  if (!fednav::bench::present_or_skip(path, "bench_eval")) return 0;
  try {
    bench_evaluation(path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_eval: %s\n", e.what());
    return 1;
  }
  return 0;
}
