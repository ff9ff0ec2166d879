#pragma once
/// @file
/// One evaluation of an estimate against a reference, as `evo_ape` and `evo_rpe` run with the same
/// settings: associate, align (the alignment applies to both ATE and RPE), then ATE and RPE.

#include <fednav/core/trajectory.hpp>
#include <fednav/eval/alignment.hpp>
#include <fednav/eval/association.hpp>
#include <fednav/eval/ate.hpp>
#include <fednav/eval/rpe.hpp>

#include <cstddef>
#include <span>

namespace fednav::eval {

/// How the two trajectories are matched.
enum class Matching {
  by_time,   ///< nearest timestamp within AssociationConfig::max_dt (TUM, EuRoC)
  by_index,  ///< pose i with pose i (KITTI pose files without times)
};

/// Settings of one evaluation; the defaults are evo's CLI defaults.
struct EvaluationConfig {
  Matching matching = Matching::by_time;  ///< how poses are paired
  AssociationConfig association;          ///< used with Matching::by_time
  Alignment alignment = Alignment::none;  ///< applied to the estimate before ATE and RPE
  RpeConfig rpe;                          ///< RPE step (default: consecutive frames)
};

/// Everything one evaluation yields.
struct EvaluationResult {
  std::size_t matched = 0;    ///< number of matched pose pairs
  AlignmentResult alignment;  ///< the transformation applied to the estimate
  AteResult ate;              ///< absolute error after alignment
  RpeResult rpe;              ///< relative error after alignment
};

/// Associates, aligns and computes ATE and RPE. Throws fednav::Error on no overlap, a degenerate
/// alignment or an RPE delta that yields no pair.
[[nodiscard]] EvaluationResult evaluate(std::span<const TimedPose> reference, std::span<const TimedPose> estimate,
                                        const EvaluationConfig& config = {});
/// The same for two trajectories.
[[nodiscard]] EvaluationResult evaluate(const Trajectory& reference, const Trajectory& estimate,
                                        const EvaluationConfig& config = {});

}  // namespace fednav::eval
