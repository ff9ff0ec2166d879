#include <fednav/registration/icp.hpp>

#include <fednav/core/error.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>

namespace fednav::registration {
namespace {

void check_config(const IcpConfig& c) {
  const auto bad = [](const std::string& what) { throw Error("icp: " + what); };
  if (c.max_iterations < 1) bad("max_iterations must be >= 1");
  if (!(c.max_correspondence_distance > 0.0)) bad("max_correspondence_distance must be > 0");
  if (!(c.final_correspondence_distance >= 0.0)) bad("final_correspondence_distance must be >= 0");
  if (!(c.distance_rmse_factor > 0.0)) bad("distance_rmse_factor must be > 0");
  if (!(c.translation_epsilon > 0.0) || !(c.rotation_epsilon > 0.0)) bad("epsilons must be > 0");
  if (c.kernel != RobustKernel::none && !(c.kernel_scale > 0.0)) bad("kernel_scale must be > 0");
  if (c.min_correspondences < 6) bad("min_correspondences must be >= 6");
  if (!(c.min_fitness >= 0.0 && c.min_fitness <= 1.0)) bad("min_fitness must be in [0, 1]");
  if (c.num_threads < 1) bad("num_threads must be >= 1");
}

double kernel_weight(RobustKernel kernel, double k, double e) {
  switch (kernel) {
    case RobustKernel::none:
      return 1.0;
    case RobustKernel::huber:
      return std::abs(e) <= k ? 1.0 : k / std::abs(e);
    case RobustKernel::geman_mcclure: {
      const double r = (k * k) / (k * k + e * e);
      return r * r;
    }
  }
  return 1.0;
}

// Normal equations of one iteration, summed over the pairs of a chunk of the source.
struct Accumulator {
  Matrix6d H = Matrix6d::Zero();        // Σ w Jᵀ J of the method
  Vector6d b = Vector6d::Zero();        // Σ w Jᵀ r
  Matrix6d H_plane = Matrix6d::Zero();  // point-to-plane Σ Jᵀ J (degeneracy), when normals exist
  std::size_t count = 0;
  double squared_distance = 0.0;        // Σ ‖T p − q‖²

  void add(const Accumulator& o) {
    H += o.H;
    b += o.b;
    H_plane += o.H_plane;
    count += o.count;
    squared_distance += o.squared_distance;
  }
};

constexpr std::size_t kNone = static_cast<std::size_t>(-1);

// `previous[i]`: the target index paired with source point i at the last iteration (kNone if
// none). Its distance bounds the search, which then visits only the nearby part of the tree; the
// result is still the exact nearest neighbour.
void accumulate(const std::vector<Eigen::Vector3d>& source, std::size_t begin, std::size_t end, const IcpTarget& target,
                const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double max_distance, const IcpConfig& config,
                std::vector<std::size_t>& previous, Accumulator& acc) {
  const double width = std::max(config.kernel_scale, max_distance / 3.0);
  const bool plane = config.method == IcpMethod::point_to_plane;
  const bool normals = target.has_normals();
  const auto& tp = target.points();
  for (std::size_t i = begin; i < end; ++i) {
    const Eigen::Vector3d x = R * source[i] + t;
    double bound = max_distance;
    if (previous[i] != kNone) {
      bound = std::min(bound, (x - target.points()[previous[i]]).norm() * (1.0 + 1e-9) + 1e-12);
    }
    const std::optional<cloud::Neighbor> nn = target.nearest_within(x, bound);
    previous[i] = nn ? nn->index : kNone;
    if (!nn) continue;
    const Eigen::Vector3d& q = tp[nn->index];
    const Eigen::Vector3d d = x - q;
    Eigen::Matrix<double, 1, 6> J_plane;
    if (normals) {
      const Eigen::Vector3d& n = target.normals()[nn->index];
      if (plane && n.isZero()) continue;  // no plane known there
      // r = nᵀ (x − q); left perturbation x ← x + ρ + φ × x gives J = [nᵀ, (x × n)ᵀ].
      J_plane << n.transpose(), x.cross(n).transpose();
      acc.H_plane.noalias() += J_plane.transpose() * J_plane;
      if (plane) {
        const double r = n.dot(d);
        const double w = kernel_weight(config.kernel, width, r);
        acc.H.noalias() += w * J_plane.transpose() * J_plane;
        acc.b.noalias() += (w * r) * J_plane.transpose();
      }
    }
    if (!plane) {
      // r = x − q; J = [I, −[x]×]: JᵀJ = [I, −[x]×; [x]×, −[x]×²], Jᵀ r = [r; x × r].
      const double w = kernel_weight(config.kernel, width, d.norm());
      const Eigen::Matrix3d X = hat(x);
      acc.H.topLeftCorner<3, 3>().diagonal().array() += w;
      acc.H.topRightCorner<3, 3>() -= w * X;
      acc.H.bottomLeftCorner<3, 3>() += w * X;
      acc.H.bottomRightCorner<3, 3>() -= w * X * X;
      acc.b.head<3>() += w * d;
      acc.b.tail<3>() += w * x.cross(d);
    }
    ++acc.count;
    acc.squared_distance += d.squaredNorm();
  }
}

Accumulator accumulate_all(const std::vector<Eigen::Vector3d>& source, const IcpTarget& target, const SE3& T,
                           double max_distance, const IcpConfig& config, std::vector<std::size_t>& previous) {
  const Eigen::Matrix3d R = T.rotation().matrix();
  const Eigen::Vector3d& t = T.translation();
  const std::size_t n = source.size();
  const auto threads = static_cast<std::size_t>(config.num_threads);
  if (threads <= 1 || n < 2000) {
    Accumulator acc;
    accumulate(source, 0, n, target, R, t, max_distance, config, previous, acc);
    return acc;
  }
  std::vector<Accumulator> parts(threads);
  std::vector<std::thread> workers;
  const std::size_t chunk = (n + threads - 1) / threads;
  for (std::size_t k = 0; k < threads; ++k) {
    const std::size_t begin = std::min(n, k * chunk), end = std::min(n, begin + chunk);
    workers.emplace_back([&, k, begin, end] { accumulate(source, begin, end, target, R, t, max_distance, config, previous, parts[k]); });
  }
  for (std::thread& w : workers) w.join();
  Accumulator acc;
  for (const Accumulator& p : parts) acc.add(p);
  return acc;
}

}  // namespace

RegistrationResult icp(const std::vector<Eigen::Vector3d>& source, const IcpTarget& target, const SE3& initial_guess,
                       const IcpConfig& config) {
  check_config(config);
  const auto start = std::chrono::steady_clock::now();
  RegistrationResult result;
  result.T_target_source = initial_guess;
  const auto finish = [&](RegistrationResult& r) -> RegistrationResult& {
    r.timings.fine_icp = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.timings.total = r.timings.fine_icp;
    return r;
  };
  if (source.size() < config.min_correspondences || target.size() < config.min_correspondences) {
    result.failure = Failure::too_few_points;
    result.failure_reason = "too_few_points: source has " + std::to_string(source.size()) + ", target " +
                            std::to_string(target.size()) + " points, ICP needs at least " +
                            std::to_string(config.min_correspondences);
    return finish(result);
  }
  if (config.method == IcpMethod::point_to_plane && !target.has_normals()) {
    throw Error("icp: point-to-plane needs target normals");
  }

  const double final_distance = config.final_correspondence_distance > 0.0
                                    ? std::min(config.final_correspondence_distance, config.max_correspondence_distance)
                                    : config.max_correspondence_distance;
  double distance = config.max_correspondence_distance;
  SE3 T = initial_guess;
  Accumulator last;
  std::vector<std::size_t> previous(source.size(), kNone);
  bool converged = false;
  for (int iteration = 1; iteration <= config.max_iterations; ++iteration) {
    last = accumulate_all(source, target, T, distance, config, previous);
    result.iterations = iteration;
    if (last.count < config.min_correspondences) {
      result.failure = Failure::no_overlap;
      result.failure_reason = "no_overlap: " + std::to_string(last.count) + " of " + std::to_string(source.size()) +
                              " source points have a target point within " + std::to_string(distance) + " m";
      result.T_target_source = T;
      return finish(result);
    }
    // Gauss–Newton step H δ = −b. A tiny Levenberg term keeps unobserved directions (a plane's
    // in-plane motion) at zero instead of letting them blow up.
    const double damping = 1e-9 * std::max(1.0, last.H.trace());
    const Vector6d delta = (last.H + damping * Matrix6d::Identity()).ldlt().solve(-last.b);
    if (!delta.allFinite()) {
      result.failure = Failure::degenerate;
      result.failure_reason = "degenerate: the ICP normal equations could not be solved";
      result.T_target_source = T;
      return finish(result);
    }
    T = SE3::exp(delta) * T;
    const double rmse = std::sqrt(last.squared_distance / static_cast<double>(last.count));
    const double next_distance = std::clamp(config.distance_rmse_factor * rmse, final_distance, distance);
    const bool settled = next_distance <= final_distance || next_distance > 0.99 * distance;
    if (settled && delta.head<3>().norm() < config.translation_epsilon &&
        delta.tail<3>().norm() < config.rotation_epsilon) {
      converged = true;
      break;
    }
    distance = next_distance;
  }

  result.T_target_source = T;
  result.num_inliers = last.count;
  result.fitness = static_cast<double>(last.count) / static_cast<double>(source.size());
  result.rmse = std::sqrt(last.squared_distance / static_cast<double>(last.count));
  result.information = last.H;
  result.degeneracy = analyse_degeneracy(target.has_normals() ? last.H_plane : last.H, last.count);
  if (!converged) {
    result.failure = Failure::not_converged;
    result.failure_reason = "not_converged: update still above epsilon after " + std::to_string(config.max_iterations) +
                            " iterations";
    return finish(result);
  }
  if (result.fitness < config.min_fitness) {
    result.failure = Failure::no_overlap;
    result.failure_reason = "no_overlap: only " + std::to_string(last.count) + " of " + std::to_string(source.size()) +
                            " source points paired (fitness " + std::to_string(result.fitness) + " < " +
                            std::to_string(config.min_fitness) + ")";
    return finish(result);
  }
  if (config.fail_on_degenerate) {
    const std::string reason = degeneracy_reason(result.degeneracy, config.degeneracy);
    if (!reason.empty()) {
      result.failure = Failure::degenerate;
      result.failure_reason = reason;
      return finish(result);
    }
  }
  result.converged = true;
  return finish(result);
}

}  // namespace fednav::registration
