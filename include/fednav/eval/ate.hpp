#pragma once
/// @file
/// Absolute trajectory error: the distance between matched positions (evo_ape, pose relation
/// "translation part"), in full 3D and in the horizontal plane.

#include <fednav/eval/association.hpp>
#include <fednav/eval/statistics.hpp>

#include <vector>

namespace fednav::eval {

/// ATE of one set of (already aligned) pose pairs.
struct AteResult {
  ErrorStatistics translation;    ///< |p_est − p_ref|, m
  ErrorStatistics horizontal;     ///< |(p_est − p_ref)_xy|, m (the paper's horizontal position error)
  std::vector<double> errors;     ///< the 3D error of each pair, m
  std::vector<double> errors_xy;  ///< the horizontal error of each pair, m
};

/// Computes the ATE of the pairs as given (align them first). Throws fednav::Error when empty.
[[nodiscard]] AteResult compute_ate(const PosePairs& pairs);

}  // namespace fednav::eval
