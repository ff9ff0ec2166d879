// libFuzzer target: the TUM trajectory parser, and the evaluation of what it returns against a
// shifted copy of itself. Only fednav::Error may escape the library; anything else crashes.
#include "fuzz_support.hpp"

#include <fednav/core/error.hpp>
#include <fednav/eval/evaluate.hpp>
#include <fednav/io/trajectory_io.hpp>

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fednav;
  const std::string text = fuzz::as_text(data, size);
  try {
    const Trajectory strict = io::parse_tum(text, "fuzz.tum");
    for (std::size_t i = 0; i < strict.size(); ++i) {
      fuzz::require(i == 0 || strict.time(i) > strict.time(i - 1), "TUM times strictly increase");
      fuzz::require(std::abs(strict.pose(i).rotation().quaternion().norm() - 1.0) < 1e-9, "unit quaternion");
    }
  } catch (const Error&) {
  }
  try {
    const auto poses = eval::timed_poses(io::parse_tum_poses(text, "fuzz.tum", io::TimeOrder::non_decreasing));
    std::vector<eval::TimedPose> shifted = poses;
    for (auto& p : shifted) p.time += 0.004;
    for (const auto alignment : {eval::Alignment::none, eval::Alignment::sim3}) {
      eval::EvaluationConfig config;
      config.alignment = alignment;
      config.rpe = {0.5, eval::DeltaUnit::metres};
      const eval::EvaluationResult r = eval::evaluate(poses, shifted, config);
      fuzz::require(r.matched > 0 && r.ate.translation.count == r.matched, "ATE over every matched pose");
      fuzz::require(std::isfinite(r.ate.translation.rmse) && std::isfinite(r.rpe.rotation_deg.rmse), "finite");
    }
  } catch (const Error&) {
  }
  return 0;
}
