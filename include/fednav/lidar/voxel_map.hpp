#pragma once
/// @file
/// The local map of the scan-to-map odometry (after KISS-ICP, Vizzo et al. 2023): world points in a
/// voxel hash, at most `max_points_per_voxel` per voxel (the first ones that arrive), dropped again
/// once the robot is farther than `max_distance` from them. Each voxel also keeps the plane fitted
/// to its points (PCA), which gives point-to-plane ICP its normals and the degeneracy measure its
/// meaning.

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

namespace fednav::lidar {

/// Map settings.
struct VoxelMapConfig {
  /// Voxel edge (m). > 0. Larger → fewer, noisier planes; the nearest-neighbour search looks at the
  /// 3x3x3 voxels around a query, so it is exact up to this distance.
  double voxel_size = 0.5;
  /// Points kept per voxel. ≥ 1. Higher → denser map, slower search.
  int max_points_per_voxel = 20;
  /// Voxels whose first point is farther than this from the robot are removed by `crop` (m). > 0.
  double max_distance = 40.0;
  /// A voxel's plane is used when it holds at least this many points ...
  int min_plane_points = 5;
  /// ... its surface variation λ3 / (λ1 + λ2 + λ3) is below this (0 on a perfect plane) ...
  double max_plane_curvature = 0.02;
  /// ... and its planarity (λ2 − λ3) / λ1 is above this (0 for points on a line). Higher → stricter.
  double min_plane_planarity = 0.2;
  /// Where the nearest point's voxel is not planar (an edge, a corner, sparse points), the plane is
  /// fitted to the query's this many nearest map points instead, with the same tests (the local
  /// plane of LOAM / FAST-LIO). 0 → off; else in [3, 16].
  int neighbor_plane_points = 5;
};

/// The map point nearest to a query.
struct MapNeighbor {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< world frame, m
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit normal of the voxel's plane (sign arbitrary)
  bool planar = false;                               ///< a plane passed the tests; else normal = 0
  /// The plane is the voxel's (fitted to up to max_points_per_voxel points, several rings and
  /// scans); false → fitted to the query's few nearest points (noisier normals).
  bool voxel_plane = false;
  double squared_distance = 0.0;  ///< m²
};

class VoxelMap {
 public:
  /// Throws fednav::Error when the configuration is out of range.
  explicit VoxelMap(const VoxelMapConfig& config = {});
  ~VoxelMap();
  VoxelMap(VoxelMap&&) noexcept;
  VoxelMap& operator=(VoxelMap&&) noexcept;
  VoxelMap(const VoxelMap&) = delete;
  VoxelMap& operator=(const VoxelMap&) = delete;

  /// Adds world points to their voxels (full voxels ignore them) and refits the planes of the
  /// voxels that changed. Non-finite points are skipped.
  void add(const std::vector<Eigen::Vector3d>& points_world);
  /// Removes the voxels whose first point is farther than max_distance from `center_world`.
  void crop(const Eigen::Vector3d& center_world);
  void clear();

  /// The nearest map point within `max_distance` (m) of `query`, searched in the 3x3x3 voxels
  /// around it, with the plane of its voxel (or of the query's nearest points, see
  /// neighbor_plane_points: those are searched up to max(max_distance, voxel_size) away).
  [[nodiscard]] std::optional<MapNeighbor> nearest(const Eigen::Vector3d& query, double max_distance) const;

  [[nodiscard]] bool empty() const { return num_voxels() == 0; }
  [[nodiscard]] std::size_t num_voxels() const;
  [[nodiscard]] std::size_t num_points() const;
  /// Every map point (world frame), voxel by voxel.
  [[nodiscard]] std::vector<Eigen::Vector3d> points() const;
  [[nodiscard]] const VoxelMapConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fednav::lidar
