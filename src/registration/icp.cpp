#include <fednav/registration/icp.hpp>

#include <fednav/core/error.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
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
  if (!(c.min_close_fitness >= 0.0 && c.min_close_fitness <= 1.0)) bad("min_close_fitness must be in [0, 1]");
  if (c.num_threads < 1) bad("num_threads must be >= 1");
  if (c.coarse_stride < 1) bad("coarse_stride must be >= 1");
  if (!(c.local_search_motion > 0.0)) bad("local_search_motion must be > 0");
  if (!(c.noise_floor_step >= 0.0)) bad("noise_floor_step must be >= 0");
  if (!(c.max_distance_shrink > 0.0 && c.max_distance_shrink <= 1.0)) bad("max_distance_shrink must be in (0, 1]");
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
  Matrix6d H_plane = Matrix6d::Zero();  // point-to-plane Σ Jᵀ J (degeneracy), when kept apart from H
  std::size_t count = 0;
  std::size_t close_count = 0;    // pairs within the final correspondence distance
  double squared_distance = 0.0;  // Σ ‖T p − q‖²
  double squared_residual = 0.0;  // Σ w r² of the method's residuals (r scalar or 3-vector)

  void add(const Accumulator& o) {
    close_count += o.close_count;
    H += o.H;
    b += o.b;
    H_plane += o.H_plane;
    count += o.count;
    squared_distance += o.squared_distance;
    squared_residual += o.squared_residual;
  }
};

constexpr std::size_t kNone = static_cast<std::size_t>(-1);

// The first multiple of `stride` at or after `begin` (the coarse phase visits every stride-th point).
std::size_t first_of_stride(std::size_t begin, std::size_t stride) { return (begin + stride - 1) / stride * stride; }

// Correspondence search over source points [begin, end). `partner[i]`: the target index paired
// with source point i at the last iteration (kNone if none), updated in place.
// Exact search: graph descent from the partner, certified exact by the graph or else finished by
// a tree search bounded by its distance (IcpTarget::nearest_from); without a graph, the partner's
// distance bounds the tree search. Either way the exact nearest neighbour within `max_distance`.
// Local search: descent on the target's k-NN graph from the partner (points without one: exact).
void search(const std::vector<Eigen::Vector3d>& source, std::size_t begin, std::size_t end, const IcpTarget& target,
            const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double max_distance, bool local, std::size_t stride,
            std::vector<std::size_t>& partner) {
  const bool graph = target.has_neighbor_graph();
  const std::size_t first = first_of_stride(begin, stride);
  for (std::size_t i = first; i < end; i += stride) {
    const Eigen::Vector3d x = R * source[i] + t;
    // A start for the search: the point's last partner, else, on the full cloud, the partner just
    // found for the previous point of this chunk (consecutive points of a scan are often close: a
    // start, not a partner; every stride-th point is too far: the descent cost more than the tree).
    const std::size_t hint = partner[i] != kNone ? partner[i] : (stride == 1 && i > first ? partner[i - 1] : kNone);
    std::optional<cloud::Neighbor> nn;
    if (hint == kNone) {
      nn = target.nearest_within(x, max_distance);
    } else if (local && partner[i] != kNone) {
      nn = target.nearest_near(x, partner[i], max_distance);
    } else if (graph) {
      nn = target.nearest_from(x, hint, max_distance);
    } else {
      // The partner's distance bounds the tree search (a tight bound prunes most of the tree).
      nn = target.nearest_within(x, std::min(max_distance, (x - target.points()[hint]).norm() * (1.0 + 1e-9) + 1e-12));
    }
    partner[i] = nn ? nn->index : kNone;
  }
}

// Normal equations over the pairs of source points [begin, end).
void accumulate(const std::vector<Eigen::Vector3d>& source, std::size_t begin, std::size_t end, const IcpTarget& target,
                const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double max_distance, double close_distance,
                const IcpConfig& config, std::size_t stride, const std::vector<std::size_t>& partner,
                std::vector<float>& pair_d2, Accumulator& acc) {
  const double close2 = close_distance * close_distance;
  const double width = std::max(config.kernel_scale, max_distance / 3.0);
  const bool plane = config.method == IcpMethod::point_to_plane;
  const bool normals = target.has_normals();
  // Point-to-plane without a kernel: H is already the unweighted point-to-plane matrix.
  const bool separate_plane = normals && (!plane || config.kernel != RobustKernel::none);
  const auto& tp = target.points();
  for (std::size_t i = first_of_stride(begin, stride); i < end; i += stride) {
    pair_d2[i] = std::numeric_limits<float>::infinity();
    if (partner[i] == kNone) continue;
    const Eigen::Vector3d x = R * source[i] + t;
    const Eigen::Vector3d& q = tp[partner[i]];
    const Eigen::Vector3d d = x - q;
    if (normals) {
      const Eigen::Vector3d& n = target.normals()[partner[i]];
      if (plane && n.isZero()) continue;  // no plane known there
      // r = nᵀ (x − q); left perturbation x ← x + ρ + φ × x gives J = [nᵀ, (x × n)ᵀ].
      Vector6d J;
      J << n, x.cross(n);
      if (separate_plane) acc.H_plane.selfadjointView<Eigen::Lower>().rankUpdate(J);
      if (plane) {
        const double r = n.dot(d);
        const double w = kernel_weight(config.kernel, width, r);
        acc.H.selfadjointView<Eigen::Lower>().rankUpdate(J, w);
        acc.b.noalias() += (w * r) * J;
        acc.squared_residual += w * r * r;
      }
    }
    if (!plane) {
      // r = x − q; J = [I, −[x]×]: JᵀJ = [I, −[x]×; [x]×, −[x]×²], Jᵀ r = [r; x × r].
      const double w = kernel_weight(config.kernel, width, d.norm());
      const Eigen::Matrix3d X = hat(x);
      acc.H.topLeftCorner<3, 3>().diagonal().array() += w;
      acc.H.bottomLeftCorner<3, 3>() += w * X;
      acc.H.bottomRightCorner<3, 3>() -= w * X * X;
      acc.b.head<3>() += w * d;
      acc.b.tail<3>() += w * x.cross(d);
      acc.squared_residual += w * d.squaredNorm();
    }
    ++acc.count;
    const double d2 = d.squaredNorm();
    pair_d2[i] = static_cast<float>(d2);
    acc.squared_distance += d2;
    if (d2 < close2) ++acc.close_count;
  }
}

// Runs body(begin, end, k) over `threads` chunks of [0, n) (inline when one thread suffices).
template <class Body>
void parallel_chunks(std::size_t n, std::size_t threads, const Body& body) {
  if (threads <= 1 || n < 2000) {
    body(0, n, 0);
    return;
  }
  std::vector<std::thread> workers;
  const std::size_t chunk = (n + threads - 1) / threads;
  for (std::size_t k = 0; k < threads; ++k) {
    const std::size_t begin = std::min(n, k * chunk), end = std::min(n, begin + chunk);
    workers.emplace_back([&body, begin, end, k] { body(begin, end, k); });
  }
  for (std::thread& w : workers) w.join();
}

// The next correspondence distance: the self-consistent d = factor · rmse(pairs closer than d),
// searched downwards from the current distance among this iteration's pairs (a smaller d keeps a
// subset of them, nearest partners do not change), kept within [final, shrink · current]. One
// pass is the rule d ← factor · rmse; iterating it here settles the distance in one or two ICP
// iterations instead of the ~10 a real scan pair needs when d follows the shrinking rmse one step
// per iteration (each change of d moves the optimum, so the updates stay above epsilon meanwhile).
double settle_distance(const std::vector<float>& pair_d2, double distance, double final_distance,
                       const IcpConfig& config) {
  const double floor = std::max(final_distance, config.max_distance_shrink * distance);
  double d = distance;
  for (int pass = 0; pass < 32; ++pass) {
    const double d2_max = d * d;
    double sum = 0.0;
    std::size_t count = 0;
    for (const float e : pair_d2) {
      if (e < d2_max) {
        sum += e;
        ++count;
      }
    }
    if (count == 0) break;
    const double next = std::clamp(config.distance_rmse_factor * std::sqrt(sum / static_cast<double>(count)), floor, d);
    if (next > 0.999 * d) return next;
    d = next;
  }
  return d;
}

struct Timers {
  double search = 0.0, solve = 0.0;
};

Accumulator accumulate_all(const std::vector<Eigen::Vector3d>& source, const IcpTarget& target, const SE3& T,
                           double max_distance, double close_distance, bool local, std::size_t stride,
                           const IcpConfig& config, std::vector<std::size_t>& partner, std::vector<float>& pair_d2,
                           Timers& timers) {
  const Eigen::Matrix3d R = T.rotation().matrix();
  const Eigen::Vector3d& t = T.translation();
  const std::size_t n = source.size();
  const auto threads = static_cast<std::size_t>(config.num_threads);
  auto t0 = std::chrono::steady_clock::now();
  parallel_chunks(n, threads, [&](std::size_t begin, std::size_t end, std::size_t /*k*/) {
    search(source, begin, end, target, R, t, max_distance, local, stride, partner);
  });
  auto t1 = std::chrono::steady_clock::now();
  timers.search += std::chrono::duration<double>(t1 - t0).count();
  std::vector<Accumulator> parts(threads <= 1 || n < 2000 ? 1 : threads);
  parallel_chunks(n, threads, [&](std::size_t begin, std::size_t end, std::size_t k) {
    accumulate(source, begin, end, target, R, t, max_distance, close_distance, config, stride, partner, pair_d2,
               parts[k]);
  });
  Accumulator acc;
  for (const Accumulator& p : parts) acc.add(p);
  // Only the lower triangles were accumulated (rankUpdate, the point-to-point blocks).
  acc.H = acc.H.selfadjointView<Eigen::Lower>();
  const bool plane = config.method == IcpMethod::point_to_plane;
  if (target.has_normals() && plane && config.kernel == RobustKernel::none) {
    acc.H_plane = acc.H;
  } else {
    acc.H_plane = acc.H_plane.selfadjointView<Eigen::Lower>();
  }
  timers.solve += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  return acc;
}

// The state of the ICP loop: the estimate, the correspondence distance and the search phase.
struct IcpLoop {
  SE3 T;
  double distance = 0.0;
  bool coarse = false;           // every coarse_stride-th source point only
  bool local = false;            // the first iteration, and every confirmation, searches exactly
  bool confirming = false;       // an exact search checking a convergence found on local partners
  int failed_confirmations = 0;  // after two, the local search stays off (it is missing partners)
  // Converged above the final distance: the distance goes on down to it (the tightening phase).
  bool tightening = false;
  bool converged = false;
};

// What a Gauss–Newton step δ says about convergence: whether it is small (within the noise floor
// or the epsilons), and whether the next iteration is likely the last.
struct StepVerdict {
  bool small = false;
  bool nearly_done = false;
};

// σ² of one residual row: Σ w r² over the rows − 6.
double residual_variance(const Accumulator& last, const IcpConfig& config) {
  const double rows = static_cast<double>(last.count) * (config.method == IcpMethod::point_to_plane ? 1.0 : 3.0);
  return last.squared_residual / std::max(1.0, rows - 6.0);
}

StepVerdict judge_step(const Vector6d& delta, const Accumulator& last, const IcpConfig& config) {
  // The noise floor: δᵀHδ is twice the cost decrease the step predicts; below σ² (the variance of
  // one residual) the step lies inside the estimate's own uncertainty ellipsoid (covariance
  // σ² H⁻¹), and further steps change the estimate by less than its noise.
  const double variance = residual_variance(last, config);
  const double step_noise = delta.dot(last.H * delta);  // δᵀHδ
  const bool within_noise = config.noise_floor_step > 0.0 && step_noise < config.noise_floor_step * variance;
  StepVerdict v;
  // A step within a few noise levels makes the next iteration likely the last; a last iteration on
  // local partners would need an exact confirmation after it, so search exactly right away.
  v.nearly_done = config.noise_floor_step > 0.0 && step_noise < 10.0 * config.noise_floor_step * variance;
  v.small = within_noise ||
            (delta.head<3>().norm() < config.translation_epsilon && delta.tail<3>().norm() < config.rotation_epsilon);
  return v;
}

// Moves the loop to its next phase after a step (`converging`: small, at a settled distance);
// false when ICP has converged. `allow_local`: the step was small enough for a local search.
bool next_phase(IcpLoop& s, bool converging, double next_distance, bool allow_local) {
  if (converging) {
    if (s.coarse) {
      // The subset has converged: continue on every point, exact neighbours for all (the others
      // have no partner yet; a neighbour's partner would be a poor start for a local search:
      // consecutive points of a scan need not be neighbours); the full cloud's own
      // tests decide convergence.
      s.coarse = false;
      s.local = false;
      s.confirming = false;
      s.distance = next_distance;
      return true;
    }
    if (!s.local) {
      s.converged = true;
      return false;
    }
    s.local = false;  // confirm with exact nearest neighbours at the new estimate
    s.confirming = true;
    s.distance = next_distance;
    return true;
  }
  if (s.confirming) ++s.failed_confirmations;
  s.confirming = false;
  s.distance = next_distance;
  s.local = allow_local && s.failed_confirmations < 2;
  return true;
}

// The result's fit and information from the last iteration's pairs (its degeneracy from
// `H_degeneracy`), and its failure when ICP did not converge, paired too few points, or (when
// configured) is degenerate.
void judge_result(const Accumulator& last, const Matrix6d& H_degeneracy, std::size_t source_size, double final_distance,
                  bool converged, const IcpConfig& config, RegistrationResult& result) {
  result.num_inliers = last.count;
  result.fitness = static_cast<double>(last.count) / static_cast<double>(source_size);
  result.rmse = std::sqrt(last.squared_distance / static_cast<double>(last.count));
  result.information = last.H;
  result.residual_variance = residual_variance(last, config);
  result.degeneracy = analyse_degeneracy(H_degeneracy, last.count);
  if (!converged) {
    result.failure = Failure::not_converged;
    result.failure_reason =
        "not_converged: update still above epsilon after " + std::to_string(config.max_iterations) + " iterations";
    return;
  }
  if (result.fitness < config.min_fitness) {
    result.failure = Failure::no_overlap;
    result.failure_reason = "no_overlap: only " + std::to_string(last.count) + " of " + std::to_string(source_size) +
                            " source points paired (fitness " + std::to_string(result.fitness) + " < " +
                            std::to_string(config.min_fitness) + ")";
    return;
  }
  // A wrong basin (a road or corridor matched a few metres off) still pairs most points within the
  // wide distance it never shrank from; few lie within the final distance.
  const double close_fitness = static_cast<double>(last.close_count) / static_cast<double>(source_size);
  if (close_fitness < config.min_close_fitness) {
    result.failure = Failure::no_overlap;
    result.failure_reason = "no_overlap: converged, but only " + std::to_string(last.close_count) + " of " +
                            std::to_string(source_size) + " source points lie within " +
                            std::to_string(final_distance) + " m of the target (fraction " +
                            std::to_string(close_fitness) + " < " + std::to_string(config.min_close_fitness) +
                            "): a wrong basin or too little overlap";
    return;
  }
  if (config.fail_on_degenerate) {
    const std::string reason = degeneracy_reason(result.degeneracy, config.degeneracy);
    if (!reason.empty()) {
      result.failure = Failure::degenerate;
      result.failure_reason = reason;
      return;
    }
  }
  result.converged = true;
}

// Gauss–Newton iterations from s.T until ICP converges or max_iterations; `last` holds the last
// iteration's pairs. False, with the failure in `result`, when the pairs run out or the normal
// equations cannot be solved.
bool iterate(const std::vector<Eigen::Vector3d>& source, const IcpTarget& target, const IcpConfig& config,
             double final_distance, IcpLoop& s, Accumulator& last, Timers& timers, RegistrationResult& result) {
  std::vector<std::size_t> partner(source.size(), kNone);
  // Squared pair distances of the last iteration (infinite: no pair, or not visited).
  std::vector<float> pair_d2(source.size(), std::numeric_limits<float>::infinity());
  double source_radius = 0.0;  // bounds how far a rotation moves a point
  for (const Eigen::Vector3d& p : source) source_radius = std::max(source_radius, p.norm());
  // Point-to-point slides slowly along planes: its local and exact partners keep disagreeing.
  const bool can_search_locally =
      config.local_search && config.method == IcpMethod::point_to_plane && target.has_neighbor_graph();
  for (int iteration = 1; iteration <= config.max_iterations; ++iteration) {
    // The coarse phase gets at most half of the iterations, so that a slow start still ends on the
    // full cloud (and its fitness and information describe every point).
    if (s.coarse && 2 * iteration > config.max_iterations) {
      s.coarse = false;
      s.local = false;
    }
    const std::size_t stride = s.coarse ? static_cast<std::size_t>(config.coarse_stride) : 1;
    last = accumulate_all(source, target, s.T, s.distance, final_distance, s.local, stride, config, partner, pair_d2,
                          timers);
    result.iterations = iteration;
    if (last.count < config.min_correspondences) {
      result.failure = Failure::no_overlap;
      result.failure_reason = "no_overlap: " + std::to_string(last.count) + " of " + std::to_string(source.size()) +
                              " source points have a target point within " + std::to_string(s.distance) + " m";
      result.T_target_source = s.T;
      return false;
    }
    // Gauss–Newton step H δ = −b. A tiny Levenberg term keeps unobserved directions (a plane's
    // in-plane motion) at zero instead of letting them blow up.
    const double damping = 1e-9 * std::max(1.0, last.H.trace());
    const Vector6d delta = (last.H + damping * Matrix6d::Identity()).ldlt().solve(-last.b);
    if (!delta.allFinite()) {
      result.failure = Failure::degenerate;
      result.failure_reason = "degenerate: the ICP normal equations could not be solved";
      result.T_target_source = s.T;
      return false;
    }
    s.T = SE3::exp(delta) * s.T;
    // The step moved every point by at most ‖δρ‖ + ‖δφ‖ r (r bounds ‖x‖): small → the partners'
    // graph neighbourhoods hold the new nearest points.
    const double motion = delta.head<3>().norm() + delta.tail<3>().norm() * (source_radius + s.T.translation().norm());
    const double next_distance = s.tightening ? std::max(final_distance, config.max_distance_shrink * s.distance)
                                              : settle_distance(pair_d2, s.distance, final_distance, config);
    // Reaching the final distance counts as settled on the RMS rule; tightening ends only on
    // pairs of the final distance, which the result's rmse then describes.
    const bool settled = next_distance > 0.99 * s.distance || (!s.tightening && next_distance <= final_distance);
    const StepVerdict v = judge_step(delta, last, config);
    if (settled && v.small && !s.coarse && !s.tightening && next_distance > final_distance) {
      // Converged with the distance above its final value: go on down to it. A real pair's source
      // points outside the overlap have partners spread over the whole window and hold the RMS
      // near d/√3 whatever the alignment, so the RMS rule can settle anywhere up to its start (the
      // MulRan keyframes: near 1 m, rmse 0.27–0.32 m), at a distance that depends on the path:
      // the same pair from two starts would end at two fits. Ending every converged run on the
      // final distance makes the fit the same from any start in the basin. Only once converged:
      // from a far start the wide window is what pulls ICP into the basin.
      s.tightening = true;
      s.local = false;
      s.confirming = false;
      s.distance = std::max(final_distance, config.max_distance_shrink * s.distance);
      continue;
    }
    const bool allow_local = can_search_locally && motion < config.local_search_motion && !v.nearly_done;
    if (!next_phase(s, settled && v.small, next_distance, allow_local)) break;
  }
  return true;
}

}  // namespace

RegistrationResult icp(const std::vector<Eigen::Vector3d>& source, const IcpTarget& target, const SE3& initial_guess,
                       const IcpConfig& config) {
  check_config(config);
  const auto start = std::chrono::steady_clock::now();
  RegistrationResult result;
  result.T_target_source = initial_guess;
  Timers timers;
  const auto finish = [&](RegistrationResult& r) -> RegistrationResult& {
    r.timings.fine_icp = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.timings.total = r.timings.fine_icp;
    r.timings.correspondences = timers.search;
    r.timings.solve = timers.solve;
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
  IcpLoop s;
  s.T = initial_guess;
  s.distance = config.max_correspondence_distance;
  s.coarse = config.coarse_stride > 1 &&
             source.size() / static_cast<std::size_t>(config.coarse_stride) >= config.coarse_min_points;
  Accumulator last;
  if (!iterate(source, target, config, final_distance, s, last, timers, result)) return finish(result);
  result.T_target_source = s.T;
  judge_result(last, target.has_normals() ? last.H_plane : last.H, source.size(), final_distance, s.converged, config,
               result);
  return finish(result);
}

}  // namespace fednav::registration
