#pragma once
/// @file
/// Point filters: non-finite, range, axis-aligned box and statistical outlier removal. Each returns
/// the kept points with their attributes, in input order.

#include <fednav/cloud/point_cloud.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <vector>

namespace fednav::cloud {

/// Points whose three coordinates are finite.
[[nodiscard]] PointCloud remove_non_finite(const PointCloud& cloud);

/// Points with min_range ≤ ‖p − origin‖ ≤ max_range (m). Throws fednav::Error when min > max.
[[nodiscard]] PointCloud range_filter(const PointCloud& cloud, double min_range, double max_range,
                                      const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

/// Points inside `box` (boundary included), or outside it when `keep_inside` is false.
[[nodiscard]] PointCloud box_filter(const PointCloud& cloud, const Eigen::AlignedBox3d& box, bool keep_inside = true);

/// Statistical outlier removal: a point is an outlier when its mean distance to its k nearest
/// neighbours exceeds the mean of that quantity over the cloud by more than std_ratio standard
/// deviations.
struct OutlierConfig {
  int k = 16;              ///< neighbours (the point itself excluded), ≥ 1
  double std_ratio = 2.0;  ///< threshold in standard deviations; lower → more points removed
};

/// Indices of the inliers of `cloud` (ascending).
[[nodiscard]] std::vector<std::size_t> statistical_inliers(const PointCloud& cloud, const OutlierConfig& config = {});

/// The inliers of `cloud` (statistical_inliers applied).
[[nodiscard]] PointCloud statistical_outlier_filter(const PointCloud& cloud, const OutlierConfig& config = {});

}  // namespace fednav::cloud
