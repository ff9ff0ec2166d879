#pragma once
/// @file
/// A static 3D k-d tree over a point set (nanoflann inside kdtree.cpp): nearest neighbour, k nearest
/// and radius search. The tree copies the points, so it stays valid whatever happens to the input.
/// Searches are const and safe to call from several threads at once.

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

namespace fednav::cloud {

/// One search result.
struct Neighbor {
  std::size_t index = 0;          ///< index into the point set the tree was built from
  double squared_distance = 0.0;  ///< m²
};

class KdTree {
 public:
  /// Builds the tree. `leaf_size`: points per leaf (higher → faster build, slower queries).
  explicit KdTree(std::vector<Eigen::Vector3d> points, int leaf_size = 16);
  ~KdTree();
  KdTree(KdTree&&) noexcept;
  KdTree& operator=(KdTree&&) noexcept;
  KdTree(const KdTree&) = delete;
  KdTree& operator=(const KdTree&) = delete;

  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] const std::vector<Eigen::Vector3d>& points() const;

  /// The nearest point; nothing when the tree is empty.
  [[nodiscard]] std::optional<Neighbor> nearest(const Eigen::Vector3d& query) const;
  /// Up to k nearest points, nearest first, written into `out` (cleared first).
  void knn(const Eigen::Vector3d& query, std::size_t k, std::vector<Neighbor>& out) const;
  /// All points within `radius` (m), written into `out` (cleared first): nearest first, or in no
  /// particular order when `sorted` is false (faster for large neighbourhoods).
  void radius(const Eigen::Vector3d& query, double radius, std::vector<Neighbor>& out, bool sorted = true) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fednav::cloud
