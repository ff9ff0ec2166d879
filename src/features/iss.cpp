#include <fednav/cloud/kdtree.hpp>
#include <fednav/cloud/resolution.hpp>
#include <fednav/core/error.hpp>
#include <fednav/features/iss.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <string>

namespace fednav::features {
namespace {

void check(const IssConfig& c) {
  const auto fail = [](const std::string& what) { throw Error("ISS configuration: " + what); };
  if (!(c.salient_radius >= 0.0) || !(c.non_max_radius >= 0.0) || !(c.density_radius >= 0.0)) fail("radii must be ≥ 0");
  if (!(c.gamma_21 > 0.0 && c.gamma_21 <= 1.0)) fail("gamma_21 must be in (0, 1], got " + std::to_string(c.gamma_21));
  if (!(c.gamma_32 > 0.0 && c.gamma_32 <= 1.0)) fail("gamma_32 must be in (0, 1], got " + std::to_string(c.gamma_32));
  if (c.min_neighbors < 1) fail("min_neighbors must be ≥ 1, got " + std::to_string(c.min_neighbors));
}

/// Zhong 2009: the weight of a point is the inverse of its neighbour count within `radius`.
std::vector<double> density_weights(const cloud::KdTree& tree, const std::vector<Eigen::Vector3d>& pts, double radius) {
  std::vector<cloud::Neighbor> nb;
  std::vector<double> weight(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    tree.radius(pts[i], radius, nb, false);
    weight[i] = 1.0 / static_cast<double>(std::max<std::size_t>(nb.size(), 1));
  }
  return weight;
}

/// Eq. 3–4: λ3 of the scatter matrix of point i's neighbours within `salient` (eq. 2) when it
/// passes both eigenvalue-ratio tests, 0 otherwise. `nb` is scratch.
double salient_lambda3(const cloud::KdTree& tree, const std::vector<Eigen::Vector3d>& pts, std::size_t i,
                       double salient, const std::vector<double>& density_weight, const IssConfig& config,
                       std::vector<cloud::Neighbor>& nb) {
  tree.radius(pts[i], salient, nb, false);
  if (nb.size() < static_cast<std::size_t>(config.min_neighbors)) return 0.0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double weight_sum = 0.0;
  for (const cloud::Neighbor& m : nb) {
    if (m.index == i) continue;
    const Eigen::Vector3d d = pts[m.index] - pts[i];
    double w = 1.0;
    if (config.weighting == IssWeighting::density) w = density_weight[m.index];
    if (config.weighting == IssWeighting::inverse_distance)
      w = 1.0 / std::sqrt(m.squared_distance);  // eq. 2 as printed
    if (!std::isfinite(w)) continue;            // a duplicate point at distance 0 has no direction
    cov.noalias() += w * d * d.transpose();
    weight_sum += w;
  }
  if (!(weight_sum > 0.0)) return 0.0;
  if (config.weighting != IssWeighting::none) cov /= weight_sum;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov, Eigen::EigenvaluesOnly);
  const double l1 = solver.eigenvalues()[2], l2 = solver.eigenvalues()[1], l3 = solver.eigenvalues()[0];
  if (!(l3 > 0.0) || !std::isfinite(l1)) return 0.0;
  return l2 / l1 < config.gamma_21 && l3 / l2 < config.gamma_32 ? l3 : 0.0;
}

/// Whether λ3 of point i is the largest within `non_max` (with at least min_neighbors there).
bool is_local_max(const cloud::KdTree& tree, const std::vector<Eigen::Vector3d>& pts,
                  const std::vector<double>& lambda3, std::size_t i, double non_max, std::size_t min_nb,
                  std::vector<cloud::Neighbor>& nb) {
  tree.radius(pts[i], non_max, nb, false);
  if (nb.size() < min_nb) return false;
  for (const cloud::Neighbor& m : nb) {
    if (lambda3[m.index] > lambda3[i]) return false;
  }
  return true;
}

}  // namespace

Keypoints detect_iss(const cloud::PointCloud& cloud, const IssConfig& config) {
  check(config);
  Keypoints out;
  std::vector<std::size_t> original;
  std::vector<Eigen::Vector3d> pts;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.points[i].allFinite()) {
      original.push_back(i);
      pts.push_back(cloud.points[i]);
    }
  }
  if (pts.size() < 2) return out;
  const cloud::KdTree tree(pts);
  const double resolution =
      (config.salient_radius > 0.0 && config.non_max_radius > 0.0) ? 0.0 : cloud::cloud_resolution(tree);
  const double salient = config.salient_radius > 0.0 ? config.salient_radius : 6.0 * resolution;
  const double non_max = config.non_max_radius > 0.0 ? config.non_max_radius : 4.0 * resolution;
  const double density_r = config.density_radius > 0.0 ? config.density_radius : salient;
  if (!(salient > 0.0) || !(non_max > 0.0)) return out;  // every point coincident: nothing is salient
  const std::size_t n = pts.size();
  const std::vector<double> density_weight =
      config.weighting == IssWeighting::density ? density_weights(tree, pts, density_r) : std::vector<double>{};
  std::vector<cloud::Neighbor> nb;
  std::vector<double> lambda3(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) lambda3[i] = salient_lambda3(tree, pts, i, salient, density_weight, config, nb);
  // Non-maximum suppression of λ3 within the non-max radius.
  const auto min_nb = static_cast<std::size_t>(config.min_neighbors);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(lambda3[i] > 0.0) || !is_local_max(tree, pts, lambda3, i, non_max, min_nb, nb)) continue;
    out.points.push_back(pts[i]);
    out.source_index.push_back(original[i]);
    out.response.push_back(static_cast<float>(lambda3[i]));
  }
  return out;
}

}  // namespace fednav::features
