#pragma once
/// @file
/// How well a transform lays one cloud on another, measured the same way for any registration
/// (ours, PCL's, Open3D's), whatever its own correspondence rules: the benchmark's and the tests'
/// common yardstick.

#include <fednav/cloud/kdtree.hpp>
#include <fednav/core/se3.hpp>

#include <Eigen/Core>

#include <vector>

namespace fednav::registration {

/// The fit of `source` moved by T_target_source on the target whose tree is `target`.
struct CloudFit {
  double rmse = 0.0;     ///< m, RMS distance of the paired source points to their nearest target point
  double fitness = 0.0;  ///< fraction of the source points paired
};

/// Pairs each source point with its nearest target point when closer than `within` (m).
/// rmse 0 and fitness 0 when nothing pairs (or the source is empty).
[[nodiscard]] CloudFit cloud_fit(const SE3& T_target_source, const std::vector<Eigen::Vector3d>& source,
                                 const cloud::KdTree& target, double within);

}  // namespace fednav::registration
