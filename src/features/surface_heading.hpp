#pragma once
// Internal to the features module: the heading of a cloud's dominant vertical surfaces, the frame
// in which Voxel-SIFT lays its grid (VoxelSiftConfig::align_grid).

#include <fednav/cloud/point_cloud.hpp>

namespace fednav::features::detail {

/// rad in [0, π/2): the heading, modulo a quarter turn, of the normals of the cloud's planar
/// vertical patches (walls, façades, shelves), found as the peak of their histogram over 4ψ. Each
/// patch is the points of one `cell`-sized cube whose smallest PCA spread is well below the middle
/// one (planar, not one scan line); one vote per patch, so dense near-range surfaces do not outvote
/// the scene. Turning the cloud by ψ₀ moves the result by ψ₀ (mod π/2), up to the histogram's
/// resolution (a quarter of a degree). 0 when the cloud has no such patch.
[[nodiscard]] double dominant_surface_heading(const cloud::PointCloud& cloud, double cell);

}  // namespace fednav::features::detail
