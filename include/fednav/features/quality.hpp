#pragma once
/// @file
/// Keypoint quality beyond the paper's keypoint count: repeatability corrected for chance, and
/// descriptor distinctiveness (precision of nearest-neighbour matches under the true transform).

#include <fednav/cloud/point_cloud.hpp>
#include <fednav/core/se3.hpp>
#include <fednav/features/keypoints.hpp>

#include <cstddef>

namespace fednav::features {

/// Settings of the quality measures.
struct QualityConfig {
  double epsilon = 0.2;   ///< m, a keypoint repeats when one of the other cloud lies this close
  int random_trials = 5;  ///< random draws averaged for the chance rate; ≥ 1
  unsigned seed = 1;      ///< random draws are reproducible
};

/// Repeatability of keypoints A (in cloud A's frame) in keypoints B (in cloud B's frame).
struct Repeatability {
  std::size_t counted = 0;   ///< keypoints of A inside the overlap (a point of cloud B within ε after T)
  std::size_t repeated = 0;  ///< of those, with a keypoint of B within ε
  double raw = 0.0;          ///< repeated / counted
  /// The same rate for as many random points of cloud A and of cloud B as there are keypoints
  /// (a dense detector repeats by luck; this measures the luck).
  double chance = 0.0;
  double corrected = 0.0;  ///< (raw − chance) / (1 − chance); 0 = no better than chance
};

/// Repeatability of `a` in `b`, where T_b_a maps cloud A's frame into cloud B's.
[[nodiscard]] Repeatability repeatability(const Keypoints& a, const Keypoints& b, const SE3& T_b_a,
                                          const cloud::PointCloud& cloud_a, const cloud::PointCloud& cloud_b,
                                          const QualityConfig& config = {});

/// Descriptor distinctiveness: every keypoint of A is matched to its nearest neighbour in B's
/// descriptor space (L2).
struct MatchPrecision {
  std::size_t matches = 0;  ///< keypoints of A with a descriptor (non-zero row)
  std::size_t correct = 0;  ///< matches whose B keypoint lies within ε of T_b_a · p_a
  double precision = 0.0;   ///< correct / matches
};

/// Throws fednav::Error when the descriptor widths differ or rows are missing.
[[nodiscard]] MatchPrecision match_precision(const Keypoints& a, const Keypoints& b, const SE3& T_b_a,
                                             const QualityConfig& config = {});

}  // namespace fednav::features
