#include <fednav/core/error.hpp>
#include <fednav/core/so3.hpp>
#include <fednav/eval/rpe.hpp>

#include <cmath>
#include <numbers>

namespace fednav::eval {

std::string to_string(DeltaUnit unit) { return unit == DeltaUnit::frames ? "f" : "m"; }

DeltaUnit parse_delta_unit(const std::string& text) {
  if (text == "f") return DeltaUnit::frames;
  if (text == "m") return DeltaUnit::metres;
  throw Error("delta unit '" + text + "' is not one of f (frames), m (metres)");
}

std::vector<std::pair<std::size_t, std::size_t>> select_rpe_pairs(const PosePairs& pairs, const RpeConfig& config) {
  std::vector<std::size_t> ids;
  if (config.unit == DeltaUnit::frames) {
    if (!(config.delta >= 1.0) || config.delta != std::floor(config.delta) || config.delta > 1e9) {
      throw Error("RPE: a delta in frames must be a positive integer, got " + std::to_string(config.delta));
    }
    const auto step = static_cast<std::size_t>(config.delta);
    for (std::size_t i = 0; i < pairs.size(); i += step) ids.push_back(i);
  } else {
    if (!(config.delta > 0.0) || !std::isfinite(config.delta)) {
      throw Error("RPE: a delta in metres must be positive, got " + std::to_string(config.delta));
    }
    // evo's filter_pairs_by_path (consecutive pairs): the tolerance plays no part here.
    double path = 0.0;
    for (std::size_t i = 1; i < pairs.size(); ++i) {
      path += (pairs.est[i].translation() - pairs.est[i - 1].translation()).norm();
      if (path >= config.delta) {
        ids.push_back(i);
        path = 0.0;
      }
    }
  }
  std::vector<std::pair<std::size_t, std::size_t>> result;
  for (std::size_t k = 1; k < ids.size(); ++k) result.emplace_back(ids[k - 1], ids[k]);
  if (result.empty()) {
    throw Error("RPE: delta = " + std::to_string(config.delta) + " " + to_string(config.unit) +
                " gives no pose pair among " + std::to_string(pairs.size()) + " matched poses; use a smaller delta");
  }
  return result;
}

RpeResult compute_rpe(const PosePairs& pairs, const RpeConfig& config) {
  RpeResult result;
  result.pairs = select_rpe_pairs(pairs, config);
  result.translation_errors.reserve(result.pairs.size());
  result.rotation_errors_deg.reserve(result.pairs.size());
  for (const auto& [i, j] : result.pairs) {
    // inverse() of an Isometry3d is [Rᵀ, −Rᵀ t], evo's se3_inverse, also for a block that is not
    // exactly orthonormal.
    const Eigen::Isometry3d Q_rel = pairs.ref[i].inverse() * pairs.ref[j];
    const Eigen::Isometry3d P_rel = pairs.est[i].inverse() * pairs.est[j];
    const Eigen::Isometry3d E = Q_rel.inverse() * P_rel;
    result.translation_errors.push_back(E.translation().norm());
    // The angle of the rotation nearest to R(E) through its quaternion, as scipy's from_matrix.
    const SO3 R_error{Eigen::Matrix3d(E.linear())};
    result.rotation_errors_deg.push_back(R_error.angle() * 180.0 / std::numbers::pi);
  }
  result.translation = compute_statistics(result.translation_errors);
  result.rotation_deg = compute_statistics(result.rotation_errors_deg);
  return result;
}

}  // namespace fednav::eval
