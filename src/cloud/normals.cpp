#include <fednav/cloud/normals.hpp>
#include <fednav/core/error.hpp>

#include <Eigen/Eigenvalues>

#include <string>

namespace fednav::cloud {

PlaneFit fit_plane(const Eigen::Matrix3d& sum_outer, const Eigen::Vector3d& sum, std::size_t count) {
  PlaneFit fit;
  if (count < 3) return fit;
  const double n = static_cast<double>(count);
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d cov = sum_outer / n - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov);
  const Eigen::Vector3d l = solver.eigenvalues().cwiseMax(0.0);  // ascending: l0 = λ3 ≤ l1 ≤ l2 = λ1
  const double total = l.sum();
  if (!(total > 0.0) || !solver.eigenvectors().allFinite()) return fit;
  fit.normal = solver.eigenvectors().col(0).normalized();
  fit.curvature = l[0] / total;
  fit.planarity = l[2] > 0.0 ? (l[1] - l[0]) / l[2] : 0.0;
  return fit;
}

Normals estimate_normals(const PointCloud& cloud, const KdTree& tree, const NormalConfig& config) {
  if (tree.size() != cloud.size()) {
    throw Error("estimate_normals: the k-d tree holds " + std::to_string(tree.size()) + " points, the cloud " +
                std::to_string(cloud.size()));
  }
  if (config.k < 3 && !(config.radius > 0.0)) {
    throw Error("estimate_normals: k must be at least 3, got " + std::to_string(config.k));
  }
  Normals out;
  out.normals.resize(cloud.size(), Eigen::Vector3d::Zero());
  out.curvature.resize(cloud.size(), 1.0);
  out.planarity.resize(cloud.size(), 0.0);
  std::vector<Neighbor> neighbors;
  const auto& pts = tree.points();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    if (config.radius > 0.0) {
      tree.radius(p, config.radius, neighbors);
    } else {
      tree.knn(p, static_cast<std::size_t>(config.k), neighbors);
    }
    // Centred on p for numerical accuracy far from the origin.
    Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const Neighbor& nb : neighbors) {
      const Eigen::Vector3d d = pts[nb.index] - p;
      sum += d;
      sum_outer.noalias() += d * d.transpose();
    }
    const PlaneFit fit = fit_plane(sum_outer, sum, neighbors.size());
    Eigen::Vector3d normal = fit.normal;
    if (normal.dot(config.viewpoint - p) < 0.0) normal = -normal;
    out.normals[i] = normal;
    out.curvature[i] = fit.curvature;
    out.planarity[i] = fit.planarity;
  }
  return out;
}

std::vector<Eigen::Vector3d> estimate_normals(const PointCloud& cloud, const KdTree& tree, int k,
                                              const Eigen::Vector3d& viewpoint) {
  NormalConfig config;
  config.k = k;
  config.viewpoint = viewpoint;
  return estimate_normals(cloud, tree, config).normals;
}

}  // namespace fednav::cloud
