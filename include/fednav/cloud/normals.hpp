#pragma once
/// @file
/// Surface normals by principal component analysis of each point's neighbourhood: the normal is
/// the eigenvector of the smallest eigenvalue of the neighbourhood covariance, turned to face a
/// viewpoint (the sensor origin by default).

#include <fednav/cloud/kdtree.hpp>
#include <fednav/cloud/point_cloud.hpp>

#include <Eigen/Core>

#include <vector>

namespace fednav::cloud {

/// How neighbourhoods are chosen.
struct NormalConfig {
  /// Neighbours per point (the point itself included), k-NN search. Range ≥ 3; higher → smoother.
  int k = 10;
  /// When > 0 (m): all neighbours within this radius instead of the k nearest. 0 → k-NN.
  double radius = 0.0;
  /// Normals are flipped to point towards this position (sensor frame: the origin).
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();
};

/// Per-point results, one entry per input point.
struct Normals {
  /// Unit normals facing the viewpoint; the zero vector where fewer than 3 neighbours were found.
  std::vector<Eigen::Vector3d> normals;
  /// Surface variation λ3 / (λ1 + λ2 + λ3) ∈ [0, 1/3] (Pauly 2002): 0 on a plane; 1 where undefined.
  std::vector<double> curvature;
  /// Planarity (λ2 − λ3) / λ1 ∈ [0, 1]: 1 on a plane; 0 where undefined.
  std::vector<double> planarity;
};

/// PCA normals of `cloud`, whose points must be the points `tree` was built from.
/// Throws fednav::Error when the sizes differ or the configuration is out of range.
[[nodiscard]] Normals estimate_normals(const PointCloud& cloud, const KdTree& tree, const NormalConfig& config = {});

/// Normals only, k nearest neighbours, facing `viewpoint`.
[[nodiscard]] std::vector<Eigen::Vector3d> estimate_normals(const PointCloud& cloud, const KdTree& tree, int k,
                                                            const Eigen::Vector3d& viewpoint = Eigen::Vector3d::Zero());

/// The PCA fit of one neighbourhood: normal (sign arbitrary), curvature and planarity as in `Normals`.
struct PlaneFit {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double curvature = 1.0;
  double planarity = 0.0;
};
/// PCA of `count` points given by their sum Σp and their sum of outer products Σp pᵀ.
/// Fewer than 3 points or a degenerate spread → the zero normal.
[[nodiscard]] PlaneFit fit_plane(const Eigen::Matrix3d& sum_outer, const Eigen::Vector3d& sum, std::size_t count);

}  // namespace fednav::cloud
