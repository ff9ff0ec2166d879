#pragma once
/// @file
/// Voxel-grid downsampling: one point per occupied voxel, either the centroid of the points inside
/// it or the first of them (KISS-ICP's choice for LiDAR odometry: no averaging across surfaces, and
/// cheap). Voxels are found by hashing their integer coordinates (cloud/voxel_index.hpp), so memory
/// grows with the number of points, never with the extent of the cloud (a cloud spread over
/// kilometres is fine).

#include <fednav/cloud/point_cloud.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace fednav::cloud {

/// Integer coordinates of the voxel holding p: floor(p / voxel_size) per axis.
/// Throws fednav::Error when p is not finite or the coordinates do not fit in 32 bits (a voxel size
/// too small for the extent, e.g. 1 mm voxels beyond 2,000 km).
[[nodiscard]] Eigen::Vector3i voxel_of(const Eigen::Vector3d& p, double voxel_size);

/// One point per occupied voxel: the centroid of its points. Intensity and time are averaged, the
/// ring is the ring of the voxel's first point. Non-finite points are skipped. Output order is the
/// order in which voxels are first met in the input (deterministic).
/// Throws fednav::Error when voxel_size is not a positive finite number.
[[nodiscard]] PointCloud voxel_downsample(const PointCloud& cloud, double voxel_size);

/// The first point of every occupied voxel of edge `voxel_size` (m), in input order; non-finite
/// points are skipped. Throws fednav::Error when voxel_size is not a positive finite number.
[[nodiscard]] std::vector<Eigen::Vector3d> voxel_subsample(const std::vector<Eigen::Vector3d>& points,
                                                           double voxel_size);

}  // namespace fednav::cloud
