#pragma once
// Internal to the features module: the Voxel-SIFT descriptor (docs/paper.md §2 step 5).

#include <fednav/cloud/point_cloud.hpp>
#include <fednav/features/keypoints.hpp>
#include <fednav/features/voxel_sift.hpp>

#include "features/sparse_voxels.hpp"

#include <cstdint>
#include <vector>

namespace fednav::features::detail {

/// One descriptor row per keypoint. `grid` is the detection grid (reused when the descriptor cell
/// equals the voxel size), `grid_neighbours` its neighbours27 when already known. A keypoint
/// without enough structure around it gets a zero row.
[[nodiscard]] Descriptors describe_keypoints(const cloud::PointCloud& cloud, const SparseVoxels& grid,
                                             const std::vector<Eigen::Vector3d>& keypoints,
                                             const VoxelSiftConfig& config,
                                             const std::vector<std::int32_t>* grid_neighbours = nullptr);

}  // namespace fednav::features::detail
