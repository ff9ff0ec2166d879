#include <fednav/lidar/scan_to_map.hpp>

#include <fednav/core/error.hpp>
#include <fednav/core/so3.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <string>

namespace fednav::lidar {
namespace {

void check(const ScanToMapConfig& c, double distance) {
  auto fail = [](const std::string& what) { throw Error("register_scan: " + what); };
  if (c.max_iterations < 1) fail("max_iterations must be at least 1");
  if (!(c.translation_epsilon > 0.0) || !(c.rotation_epsilon > 0.0)) fail("the epsilons must be positive");
  if (!(c.kernel_factor > 0.0)) fail("kernel_factor must be positive");
  if (c.min_correspondences < 6) fail("min_correspondences must be at least 6");
  if (!(c.noise_floor_step >= 0.0)) fail("noise_floor_step must be >= 0");
  if (!(distance > 0.0) || !std::isfinite(distance)) {
    fail("the correspondence distance must be a positive finite number, got " + std::to_string(distance));
  }
}

// The normal equations of one linearisation.
struct Normal {
  Matrix6d H = Matrix6d::Zero();
  Vector6d b = Vector6d::Zero();
  double weight_sum = 0.0;
  double weighted_squares = 0.0;
  std::size_t pairs = 0;
  std::size_t planar = 0;
  // The same over the pairs whose plane is a voxel's: the degeneracy measure (below).
  Matrix6d H_voxel = Matrix6d::Zero();
  double weight_voxel = 0.0;
  std::size_t pairs_voxel = 0;
};

Normal linearise(const std::vector<Eigen::Vector3d>& points_body, const VoxelMap& map, const SE3& T, double tau,
                 double kappa, bool fallback) {
  Normal n;
  const Eigen::Matrix3d R = T.rotation().matrix();
  const Eigen::Vector3d& t = T.translation();
  const double k2 = kappa * kappa;
  for (const Eigen::Vector3d& p : points_body) {
    const Eigen::Vector3d a = R * p;  // lever arm from the body origin, world axes
    const Eigen::Vector3d pw = a + t;
    const std::optional<MapNeighbor> q = map.nearest(pw, tau);
    if (!q) continue;
    const Eigen::Vector3d d = pw - q->point;
    if (q->planar) {
      // Point-to-plane: r = nᵀ d, ∂r/∂δp = nᵀ, ∂r/∂δφ = −nᵀ[a×] = (a × n)ᵀ.
      const double r = q->normal.dot(d);
      Vector6d J;
      J << q->normal, a.cross(q->normal);
      const double w = std::pow(k2 / (k2 + r * r), 2);  // Geman–McClure IRLS weight
      n.H.selfadjointView<Eigen::Upper>().rankUpdate(J, w);
      n.b += w * r * J;
      n.weight_sum += w;
      n.weighted_squares += w * r * r;
      ++n.planar;
      if (q->voxel_plane) {
        n.H_voxel.selfadjointView<Eigen::Upper>().rankUpdate(J, w);
        n.weight_voxel += w;
        ++n.pairs_voxel;
      }
    } else if (fallback) {
      // Point-to-point: r = d, J = [I, −[a×]].
      const double e2 = d.squaredNorm();
      const double w = std::pow(k2 / (k2 + e2), 2);
      Eigen::Matrix<double, 3, 6> J;
      J << Eigen::Matrix3d::Identity(), -hat(a);
      n.H.selfadjointView<Eigen::Upper>().rankUpdate(J.transpose(), w);
      n.b += w * J.transpose() * d;
      n.weight_sum += 3.0 * w;
      n.weighted_squares += w * e2;
    } else {
      continue;
    }
    ++n.pairs;
  }
  n.H.triangularView<Eigen::StrictlyLower>() = n.H.transpose().triangularView<Eigen::StrictlyLower>();
  n.H_voxel.triangularView<Eigen::StrictlyLower>() = n.H_voxel.transpose().triangularView<Eigen::StrictlyLower>();
  return n;
}

// The matrix whose conditioning decides degeneracy, normalised: that of the voxel-plane pairs when
// there are enough of them and they are at least half of the planar pairs. The normals fitted to a
// query's few neighbours can straddle an edge (a floor ring's arc beside a wall) and tilt, which
// lends a corridor's axis information it lacks. But while the map is young (one or two scans from
// about one place) only the walls' voxels are planar: the floor and the ceiling hold one ring per
// voxel, a line, and constrain the height through neighbour planes alone. The voxel-plane pairs are
// then a biased minority (a room's first registration: 150 of 730, all on walls), and their matrix
// would call the height of a room with a floor unconstrained.
Matrix6d conditioning_matrix(const Normal& n, std::size_t min_pairs) {
  if (n.pairs_voxel >= min_pairs && 2 * n.pairs_voxel >= n.planar && n.weight_voxel > 0.0) {
    return n.H_voxel / n.weight_voxel;
  }
  return n.H / n.weight_sum;
}

// The step meets the epsilons, or is within the noise (ScanToMapConfig::noise_floor_step).
bool small_step(const Vector6d& delta, const Normal& n, const ScanToMapConfig& config) {
  if (delta.head<3>().norm() < config.translation_epsilon && delta.tail<3>().norm() < config.rotation_epsilon)
    return true;
  if (!(n.weight_sum > 6.0)) return false;  // no residual variance from six weights or fewer
  const double variance = n.weighted_squares / (n.weight_sum - 6.0);
  return delta.dot(n.H * delta) < config.noise_floor_step * variance;
}

}  // namespace

ScanToMapResult register_scan(const std::vector<Eigen::Vector3d>& points_body, const VoxelMap& map,
                              const SE3& T_world_body_guess, double max_correspondence_distance,
                              const ScanToMapConfig& config) {
  check(config, max_correspondence_distance);
  ScanToMapResult result;
  result.T_world_body = T_world_body_guess;
  const double kappa = config.kernel_factor * max_correspondence_distance;
  SE3 T = T_world_body_guess;
  Normal n;
  for (int it = 0; it < config.max_iterations; ++it) {
    n = linearise(points_body, map, T, max_correspondence_distance, kappa, config.point_to_point_fallback);
    if (n.pairs < config.min_correspondences || !(n.weight_sum > 6.0)) {
      result.failure = "too few correspondences with the map: " + std::to_string(n.pairs) + " < " +
                       std::to_string(config.min_correspondences) + " within " +
                       std::to_string(max_correspondence_distance) + " m";
      result.correspondences = n.pairs;
      return result;
    }
    Matrix6d A = n.H;
    result.held_directions.clear();
    if (config.hold_degenerate_directions) {
      // Directions whose normalised translation information is below the threshold get a stiff
      // damping: the step does not move along them, the guess stands (solution remapping).
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(conditioning_matrix(n, config.min_correspondences).topLeftCorner<3, 3>());
      for (int k = 0; k < 3; ++k) {
        if (eig.eigenvalues()(k) < config.degeneracy.min_translation_eigenvalue) {
          const Eigen::Vector3d v = eig.eigenvectors().col(k);
          A.topLeftCorner<3, 3>() += 1e3 * n.weight_sum * v * v.transpose();
          result.held_directions.push_back(v);
        }
      }
    }
    const Vector6d delta = -A.ldlt().solve(n.b);
    if (!delta.allFinite()) {
      result.failure = "the normal equations are singular";
      return result;
    }
    T = SE3(SO3::exp(delta.tail<3>()) * T.rotation(), T.translation() + delta.head<3>());
    result.iterations = it + 1;
    if (small_step(delta, n, config)) {
      result.converged = true;
      break;
    }
  }
  result.ok = true;
  result.T_world_body = T;
  result.correspondences = n.pairs;
  result.planar = n.planar;
  result.fitness = points_body.empty() ? 0.0 : static_cast<double>(n.pairs) / static_cast<double>(points_body.size());
  result.information = n.H;
  result.weight_sum = n.weight_sum;
  result.residual_variance = n.weighted_squares / (n.weight_sum - 6.0);
  result.degeneracy = registration::analyse_degeneracy(conditioning_matrix(n, config.min_correspondences), 1);
  result.degeneracy_reason = registration::degeneracy_reason(result.degeneracy, config.degeneracy);
  return result;
}

}  // namespace fednav::lidar
