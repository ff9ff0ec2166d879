#include <fednav/registration/ransac.hpp>

#include <fednav/core/error.hpp>
#include <fednav/registration/rigid_fit.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace fednav::registration {
namespace {

void check_config(const RansacConfig& c) {
  const auto bad = [](const std::string& what) { throw Error("ransac_rigid: " + what); };
  if (!(c.inlier_threshold > 0.0)) bad("inlier_threshold must be > 0");
  if (!(c.edge_similarity > 0.0 && c.edge_similarity < 1.0)) bad("edge_similarity must be in (0, 1)");
  if (!(c.min_edge_length >= 0.0)) bad("min_edge_length must be >= 0");
  if (c.max_iterations < 1) bad("max_iterations must be >= 1");
  if (!(c.confidence > 0.0 && c.confidence < 1.0)) bad("confidence must be in (0, 1)");
  if (c.min_inliers < 3) bad("min_inliers must be >= 3");
}

// Samples needed for `confidence` with inlier ratio w and 3-point samples.
double adaptive_iterations(double w, double confidence) {
  const double all_inliers = w * w * w;
  if (all_inliers >= 1.0) return 1.0;
  if (all_inliers <= 0.0) return std::numeric_limits<double>::infinity();
  return std::log(1.0 - confidence) / std::log(1.0 - all_inliers);
}

struct Score {
  std::size_t inliers = 0;
  double squared_error = std::numeric_limits<double>::infinity();  // sum over inliers
  [[nodiscard]] bool better_than(const Score& o) const {
    return inliers > o.inliers || (inliers == o.inliers && squared_error < o.squared_error);
  }
};

Score score(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
            const std::vector<Correspondence>& matches, const SE3& T, double threshold) {
  const double t2 = threshold * threshold;
  const Eigen::Matrix3d R = T.rotation().matrix();
  Score s;
  s.squared_error = 0.0;
  for (const Correspondence& m : matches) {
    const double e = (R * src[m.source] + T.translation() - tgt[m.target]).squaredNorm();
    if (e < t2) {
      ++s.inliers;
      s.squared_error += e;
    }
  }
  return s;
}

}  // namespace

std::vector<std::size_t> ransac_inliers(const std::vector<Eigen::Vector3d>& src,
                                        const std::vector<Eigen::Vector3d>& tgt,
                                        const std::vector<Correspondence>& matches, const SE3& T, double threshold) {
  const double t2 = threshold * threshold;
  const Eigen::Matrix3d R = T.rotation().matrix();
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const Correspondence& m = matches[i];
    if ((R * src[m.source] + T.translation() - tgt[m.target]).squaredNorm() < t2) out.push_back(i);
  }
  return out;
}

namespace {

void check_matches(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                   const std::vector<Correspondence>& matches) {
  for (const Correspondence& m : matches) {
    if (m.source >= src.size() || m.target >= tgt.size()) {
      throw Error("ransac_rigid: match (" + std::to_string(m.source) + ", " + std::to_string(m.target) +
                  ") out of range for " + std::to_string(src.size()) + " source and " + std::to_string(tgt.size()) +
                  " target keypoints");
    }
  }
}

// Pre-rejection: a rigid motion preserves the three edge lengths of the sample's triangle (each at
// least min_edge_length, source and target lengths within edge_similarity).
bool edges_consistent(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                      const std::vector<Correspondence>& matches, const std::array<std::size_t, 3>& s, double min_edge2,
                      double similarity2) {
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3;
    const double ls = (src[matches[s[a]].source] - src[matches[s[b]].source]).squaredNorm();
    const double lt = (tgt[matches[s[a]].target] - tgt[matches[s[b]].target]).squaredNorm();
    if (!(ls >= min_edge2 && std::min(ls, lt) >= similarity2 * std::max(ls, lt))) return false;
  }
  return true;
}

// The best-scoring motion fitted to random 3-match samples, drawn until the adaptive count for
// the configured confidence (or max_iterations) is reached.
struct Hypothesis {
  Score score;
  SE3 T;
  int drawn = 0;
};

Hypothesis best_hypothesis(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                           const std::vector<Correspondence>& matches, const RansacConfig& config) {
  const std::size_t n = matches.size();
  std::mt19937_64 rng(config.seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  const double min_edge2 = config.min_edge_length * config.min_edge_length;
  const double similarity2 = config.edge_similarity * config.edge_similarity;
  Hypothesis best;
  best.score.inliers = 0;
  double needed = static_cast<double>(config.max_iterations);
  std::vector<Eigen::Vector3d> sample_src(3), sample_tgt(3);
  while (best.drawn < config.max_iterations && static_cast<double>(best.drawn) < needed) {
    ++best.drawn;
    std::array<std::size_t, 3> s{pick(rng), pick(rng), pick(rng)};
    if (s[0] == s[1] || s[0] == s[2] || s[1] == s[2]) continue;
    if (!edges_consistent(src, tgt, matches, s, min_edge2, similarity2)) continue;
    for (int a = 0; a < 3; ++a) {
      sample_src[a] = src[matches[s[a]].source];
      sample_tgt[a] = tgt[matches[s[a]].target];
    }
    const std::optional<SE3> T = fit_rigid(sample_src, sample_tgt);
    if (!T) continue;
    const Score sc = score(src, tgt, matches, *T, config.inlier_threshold);
    if (sc.better_than(best.score)) {
      best.score = sc;
      best.T = *T;
      needed = std::min(
          needed, adaptive_iterations(static_cast<double>(sc.inliers) / static_cast<double>(n), config.confidence));
    }
  }
  return best;
}

// Least-squares refit of T on its inliers, repeated while the inlier set grows (at most a few
// times); `inliers` holds the final set.
SE3 refit_on_inliers(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                     const std::vector<Correspondence>& matches, SE3 T, double threshold,
                     std::vector<std::size_t>& inliers) {
  for (int round = 0; round < 3 && inliers.size() >= 3; ++round) {
    std::vector<Eigen::Vector3d> ps, qs;
    for (std::size_t i : inliers) {
      ps.push_back(src[matches[i].source]);
      qs.push_back(tgt[matches[i].target]);
    }
    const std::optional<SE3> refit = fit_rigid(ps, qs);
    if (!refit) break;
    std::vector<std::size_t> next = ransac_inliers(src, tgt, matches, *refit, threshold);
    if (next.size() < inliers.size()) break;
    const bool same = next == inliers;
    T = *refit;
    inliers = std::move(next);
    if (same) break;
  }
  return T;
}

}  // namespace

RegistrationResult ransac_rigid(const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& tgt,
                                const std::vector<Correspondence>& matches, const RansacConfig& config) {
  check_config(config);
  check_matches(src, tgt, matches);
  RegistrationResult result;
  const std::size_t n = matches.size();
  if (n < 3 || n < config.min_inliers) {
    result.failure = Failure::too_few_matches;
    result.failure_reason = "too_few_matches: " + std::to_string(n) + " descriptor matches, RANSAC needs at least " +
                            std::to_string(std::max<std::size_t>(3, config.min_inliers));
    return result;
  }
  const Hypothesis best = best_hypothesis(src, tgt, matches, config);
  result.iterations = best.drawn;
  std::vector<std::size_t> inliers = best.score.inliers >= 3
                                         ? ransac_inliers(src, tgt, matches, best.T, config.inlier_threshold)
                                         : std::vector<std::size_t>{};
  const SE3 T = refit_on_inliers(src, tgt, matches, best.T, config.inlier_threshold, inliers);
  result.T_target_source = T;
  result.num_inliers = inliers.size();
  result.fitness = static_cast<double>(inliers.size()) / static_cast<double>(n);
  double sum = 0.0;
  for (std::size_t i : inliers) {
    sum += (T * src[matches[i].source] - tgt[matches[i].target]).squaredNorm();
  }
  result.rmse = inliers.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(inliers.size()));
  if (inliers.size() < config.min_inliers) {
    result.failure = Failure::no_consensus;
    result.failure_reason = "no_consensus: best RANSAC hypothesis has " + std::to_string(inliers.size()) + " of " +
                            std::to_string(n) + " matches as inliers, at least " + std::to_string(config.min_inliers) +
                            " needed";
    return result;
  }
  result.converged = true;
  return result;
}

}  // namespace fednav::registration
