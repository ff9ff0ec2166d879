#include <fednav/eval/evaluate.hpp>

namespace fednav::eval {

EvaluationResult evaluate(std::span<const TimedPose> reference, std::span<const TimedPose> estimate,
                          const EvaluationConfig& config) {
  PosePairs pairs = config.matching == Matching::by_time ? associate_by_time(reference, estimate, config.association)
                                                         : associate_by_index(reference, estimate);
  EvaluationResult result;
  result.matched = pairs.size();
  // As evo's CLI: the alignment is estimated once and applies to both metrics.
  result.alignment = align(pairs, config.alignment);
  result.ate = compute_ate(pairs);
  result.rpe = compute_rpe(pairs, config.rpe);
  return result;
}

EvaluationResult evaluate(const Trajectory& reference, const Trajectory& estimate, const EvaluationConfig& config) {
  return evaluate(timed_poses(reference), timed_poses(estimate), config);
}

}  // namespace fednav::eval
