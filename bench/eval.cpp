// Cost of one `fednav eval` computation on a 20k-pose pair: association, Sim(3) alignment, ATE and
// RPE, against evo's association algorithm done the way evo does it (for every pose, argmin over all
// timestamps of the other trajectory: O(n·m)), run in the same process.
// Data: TUM fr2/desk ground truth (20957 poses) as reference; the estimate is the same poses 3 ms
// later with a 1 cm / 0.5° perturbation.
#include <fednav/core/so3.hpp>
#include <fednav/eval/evaluate.hpp>
#include <fednav/io/trajectory_io.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <class F>
double median_ms(int repeats, F&& f) {
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    const auto start = Clock::now();
    f();
    times.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
  }
  return median(times);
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

}  // namespace

int main() {
  using namespace fednav;
  const std::string path = std::string(FEDNAV_SHARED_DATA_DIR) + "/trajectories/fr2_desk_groundtruth.txt";
  if (!std::filesystem::exists(path)) {
    std::printf("bench_eval: shared data missing: %s\n", path.c_str());
    return 0;
  }
  const auto ref = eval::timed_poses(io::read_tum_poses(path, io::TimeOrder::non_decreasing));
  std::vector<eval::TimedPose> est = ref;
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (auto& p : est) {
    p.time += 0.003;
    p.T_world_body.translation() += 0.01 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    p.T_world_body.linear() =
        p.T_world_body.linear() * SO3::exp(0.0087 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng))).matrix();
  }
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
  return 0;
}
