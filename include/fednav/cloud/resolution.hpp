#pragma once
/// @file
/// The resolution of a cloud: the mean distance from a point to its nearest other point, the unit
/// in which keypoint radii are usually given (PCL's ISS examples: salient radius 6x resolution).

#include <fednav/cloud/kdtree.hpp>

#include <cstddef>

namespace fednav::cloud {

/// Mean distance (m) from every `stride`-th point (stride ≥ 1; 1 = every point) to its nearest
/// point at a non-zero distance: duplicated points (common in merged scans) do not drag it to 0.
/// 0 when there are fewer than 2 distinct points.
[[nodiscard]] double cloud_resolution(const KdTree& tree, std::size_t stride = 1);

}  // namespace fednav::cloud
