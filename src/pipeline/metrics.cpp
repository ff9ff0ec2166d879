#include <fednav/core/error.hpp>
#include <fednav/eval/evaluate.hpp>
#include <fednav/pipeline/metrics.hpp>

namespace fednav::pipeline {
namespace {

// Ground truth and estimate at the same instants: the ground truth's samples, at most `rate` per
// second, inside the estimate's span.
struct Paired {
  std::vector<Time> times;
  std::vector<SE3> truth, estimate;
};

Paired pair_up(const io::SampleSeries<NavState>& groundtruth, const Trajectory& estimate, double rate) {
  Paired p;
  if (estimate.empty()) return p;
  Time last = -1e300;
  const auto reader = groundtruth.reader();
  while (const std::optional<NavState> state = reader->next()) {
    const NavState& gt = *state;
    if (gt.time - last < 1.0 / rate - 1e-9) continue;
    const auto T = estimate.interpolate(gt.time);
    if (!T) continue;
    p.times.push_back(gt.time);
    p.truth.push_back(gt.T_world_body);
    p.estimate.push_back(*T);
    last = gt.time;
  }
  return p;
}

std::vector<eval::TimedPose> timed(const std::vector<Time>& times, const std::vector<SE3>& poses) {
  std::vector<eval::TimedPose> out(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    out[i].time = times[i];
    out[i].T_world_body.matrix() = poses[i].matrix();
  }
  return out;
}

}  // namespace

std::vector<std::pair<Time, double>> horizontal_errors(const std::vector<NavState>& groundtruth,
                                                       const Trajectory& estimate, double rate) {
  return horizontal_errors(io::SampleSeries(groundtruth), estimate, rate);
}

std::vector<std::pair<Time, double>> horizontal_errors(const io::SampleSeries<NavState>& groundtruth,
                                                       const Trajectory& estimate, double rate) {
  const Paired p = pair_up(groundtruth, estimate, rate);
  std::vector<std::pair<Time, double>> out(p.times.size());
  for (std::size_t i = 0; i < p.times.size(); ++i)
    out[i] = {p.times[i], (p.estimate[i].translation() - p.truth[i].translation()).head<2>().norm()};
  return out;
}

MethodMetrics compute_metrics(const std::vector<NavState>& groundtruth, const Trajectory& estimate, bool sim3,
                              double rate) {
  return compute_metrics(io::SampleSeries(groundtruth), estimate, sim3, rate);
}

MethodMetrics compute_metrics(const io::SampleSeries<NavState>& groundtruth, const Trajectory& estimate, bool sim3,
                              double rate) {
  const Paired p = pair_up(groundtruth, estimate, rate);
  if (p.times.size() < 3)
    throw Error("the estimate shares " + std::to_string(p.times.size()) +
                " instants with the ground truth (at least 3 needed)");
  std::vector<double> errors(p.times.size());
  for (std::size_t i = 0; i < p.times.size(); ++i)
    errors[i] = (p.estimate[i].translation() - p.truth[i].translation()).head<2>().norm();
  MethodMetrics m;
  m.horizontal = eval::compute_statistics(errors);
  m.final_horizontal = errors.back();
  const double span = groundtruth.last_time() - groundtruth.first_time();
  m.coverage = span > 0.0 ? (p.times.back() - p.times.front()) / span : 0.0;

  eval::EvaluationConfig config;
  config.alignment = sim3 ? eval::Alignment::sim3 : eval::Alignment::se3;
  m.ate_alignment = sim3 ? "sim3" : "se3";
  try {
    const auto truth = timed(p.times, p.truth);
    const auto est = timed(p.times, p.estimate);
    m.ate = eval::evaluate(truth, est, config).ate.translation;
  } catch (const Error& e) {
    m.ate_note = e.what();  // a degenerate alignment (e.g. an estimate standing still): no ATE figure
  }
  return m;
}

}  // namespace fednav::pipeline
