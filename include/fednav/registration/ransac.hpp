#pragma once
/// @file
/// RANSAC over putative keypoint correspondences (the paper's Fig. 2, "RANSAC rejects wrong matches
/// and gives the initial transform"): minimal samples of 3 correspondences, a cheap pre-rejection
/// of samples whose triangle edges disagree (a rigid motion keeps lengths), an adaptive iteration
/// count from the best inlier ratio, and a final least-squares fit on all inliers.

#include <fednav/registration/correspondences.hpp>
#include <fednav/registration/registration_result.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace fednav::registration {

/// RANSAC settings.
struct RansacConfig {
  /// A correspondence is an inlier when ‖T p − q‖ is below this (m). About 2–3 voxel sizes for
  /// keypoints taken from a voxel grid; higher → more tolerant, less precise.
  double inlier_threshold = 0.3;
  /// Pre-rejection: a sample is kept only when, for each of its three edges, the shorter of the
  /// source and target lengths is at least this fraction of the longer. Range (0, 1); higher →
  /// stricter (rejects more samples before fitting).
  double edge_similarity = 0.9;
  /// Pre-rejection: every source edge must be at least this long (m); near-degenerate triangles fix
  /// the rotation badly.
  double min_edge_length = 0.5;
  /// Iteration cap (samples drawn, pre-rejected ones included).
  int max_iterations = 20000;
  /// Stop when the probability of having drawn at least one all-inlier sample reaches this; the
  /// adaptive count is log(1 − p) / log(1 − w³), w the best inlier ratio so far. Range (0, 1).
  double confidence = 0.999;
  /// Fewest inliers for a result; fewer → Failure::no_consensus. ≥ 3. Higher → fewer false
  /// consensus sets, more failures on scans with few repeatable keypoints (the fine ICP's overlap
  /// check catches a wrong consensus later).
  std::size_t min_inliers = 6;
  /// Seed of the sampler: equal seeds → equal results.
  std::uint64_t seed = 42;
};

/// The RANSAC estimate of T_target_source from `matches` between source and target keypoints.
/// `iterations` is the number of samples drawn, `num_inliers` the inliers of the final fit,
/// `fitness` the inlier fraction of the matches, `rmse` the inliers' residual (m). Fails with
/// too_few_matches (fewer than 3 matches or than min_inliers) or no_consensus. Throws
/// fednav::Error when a match index is out of range or the configuration is out of range.
[[nodiscard]] RegistrationResult ransac_rigid(const std::vector<Eigen::Vector3d>& source_keypoints,
                                              const std::vector<Eigen::Vector3d>& target_keypoints,
                                              const std::vector<Correspondence>& matches,
                                              const RansacConfig& config = {});

/// Indices into `matches` of the inliers of T (‖T p − q‖ < threshold).
[[nodiscard]] std::vector<std::size_t> ransac_inliers(const std::vector<Eigen::Vector3d>& source_keypoints,
                                                      const std::vector<Eigen::Vector3d>& target_keypoints,
                                                      const std::vector<Correspondence>& matches, const SE3& T,
                                                      double threshold);

}  // namespace fednav::registration
