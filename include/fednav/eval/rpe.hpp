#pragma once
/// @file
/// Relative pose error (evo_rpe with consecutive pairs): for pose pairs (i, j) a fixed number of
/// frames or a travelled distance apart, the error motion
///   E = (Q_i⁻¹ Q_j)⁻¹ (P_i⁻¹ P_j)
/// (Q reference, P estimate; Sturm et al., TUM RGB-D benchmark, IROS 2012), reported as its
/// translation norm (m) and rotation angle (deg).

#include <fednav/eval/association.hpp>
#include <fednav/eval/statistics.hpp>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace fednav::eval {

/// How the RPE step is measured.
enum class DeltaUnit {
  frames,  ///< index distance between the matched poses
  metres,  ///< travelled path length of the estimate
};

/// "f" or "m".
[[nodiscard]] std::string to_string(DeltaUnit unit);
/// Parses "f" | "m"; throws fednav::Error otherwise.
[[nodiscard]] DeltaUnit parse_delta_unit(const std::string& text);

/// RPE settings (evo_rpe: --delta, --delta_unit; consecutive pairs, not all pairs).
struct RpeConfig {
  double delta = 1.0;  ///< step between the poses of a pair: frames (a positive integer) or metres (> 0)
  DeltaUnit unit = DeltaUnit::frames;  ///< unit of `delta`
};

/// RPE of one set of pose pairs.
struct RpeResult {
  ErrorStatistics translation;                             ///< |t(E)|, m
  ErrorStatistics rotation_deg;                            ///< angle of R(E), deg
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  ///< (i, j) indices into the PosePairs
  std::vector<double> translation_errors;                  ///< per pair, m
  std::vector<double> rotation_errors_deg;                 ///< per pair, deg
};

/// The pairs (i, j) as evo's filters with all_pairs = false, chosen on the estimated poses:
/// - frames: i = 0, δ, 2δ, ... and j the next of them;
/// - metres: walking the estimate, an index is taken each time the path since the last taken one
///   (since pose 0 at first) reaches δ; consecutive taken indices form the pairs.
/// Throws fednav::Error for a bad delta or when no pair results.
[[nodiscard]] std::vector<std::pair<std::size_t, std::size_t>> select_rpe_pairs(const PosePairs& pairs,
                                                                                const RpeConfig& config);

/// Computes the RPE of the pairs as given (align them first, as evo's CLI does).
[[nodiscard]] RpeResult compute_rpe(const PosePairs& pairs, const RpeConfig& config = {});

}  // namespace fednav::eval
