#pragma once
/// @file
/// Closed-form least-squares rigid fit of corresponding point pairs (Umeyama 1991 without scale,
/// the Kabsch/Horn solution): T = argmin Σ w_i ‖T p_i − q_i‖².

#include <fednav/core/se3.hpp>

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace fednav::registration {

/// The rigid motion T_target_source minimising Σ w_i ‖T source_i − target_i‖², with reflections
/// excluded (det R = +1). `weights` empty → all 1. Nothing when fewer than 3 pairs, the sizes
/// differ, the total weight is not positive, or the source points are collinear (rotation not
/// determined; tolerance: second singular value below 1e-12 of the first).
[[nodiscard]] std::optional<SE3> fit_rigid(const std::vector<Eigen::Vector3d>& source,
                                           const std::vector<Eigen::Vector3d>& target,
                                           const std::vector<double>& weights = {});

}  // namespace fednav::registration
