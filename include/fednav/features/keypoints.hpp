#pragma once
/// @file
/// The output of every keypoint detector of fednav: positions, the input point each came from,
/// and (when a descriptor was computed) one descriptor row per keypoint.

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace fednav::features {

/// One row per keypoint, float, row-major (contiguous rows for k-d trees over descriptor space).
using Descriptors = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Keypoints of one cloud.
struct Keypoints {
  /// Keypoint positions, m, in the input cloud's frame (Voxel-SIFT: the input point nearest the
  /// refined extremum; ISS: the input point itself).
  std::vector<Eigen::Vector3d> points;
  /// Index of each keypoint in the input cloud (same length as `points`).
  std::vector<std::size_t> source_index;
  /// Row i describes keypoint i; 0 columns (and 0 rows) when no descriptor was computed.
  Descriptors descriptors;
  /// Detector response of each keypoint (Voxel-SIFT: |DoG| at the extremum; ISS: λ3); higher → stronger.
  std::vector<float> response;

  [[nodiscard]] std::size_t size() const { return points.size(); }
  [[nodiscard]] bool empty() const { return points.empty(); }
};

}  // namespace fednav::features
