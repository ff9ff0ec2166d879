#pragma once
/// @file
/// From a LidarScan to the point sets the odometry works on: the returns within the range limits
/// with their time offsets, and voxel subsampling that keeps one original point per voxel (the
/// first met; KISS-ICP's choice: no averaging across surfaces, and cheap).

#include <fednav/cloud/voxel_grid.hpp>
#include <fednav/core/se3.hpp>
#include <fednav/core/sensor_data.hpp>

#include <Eigen/Core>

#include <vector>

namespace fednav::lidar {

/// Points in the LiDAR frame with the time of each after the sweep's start (s).
struct TimedPoints {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> times;
};

/// The finite returns of `scan` with min_range ≤ ‖p‖ ≤ max_range (m, LiDAR frame).
/// Throws fednav::Error when min_range > max_range.
[[nodiscard]] TimedPoints scan_points(const LidarScan& scan, double min_range, double max_range);

/// The points moved by T: T p for each p.
[[nodiscard]] std::vector<Eigen::Vector3d> transformed(const std::vector<Eigen::Vector3d>& points, const SE3& T);

/// The first point of every occupied voxel (cloud/voxel_grid.hpp), the subsampling the odometry
/// applies to its point sets.
using cloud::voxel_subsample;

}  // namespace fednav::lidar
