#include <fednav/cloud/kdtree.hpp>
#include <fednav/core/error.hpp>
#include <fednav/features/quality.hpp>

#include <random>
#include <string>

namespace fednav::features {
namespace {

/// Share of points `a` (mapped by T) inside the overlap that have a point of `b` within ε.
void repeat_rate(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b, const SE3& T,
                 const cloud::KdTree& overlap, double eps, std::size_t& counted, std::size_t& repeated) {
  counted = repeated = 0;
  if (a.empty()) return;
  const cloud::KdTree tree_b(b);
  const double eps2 = eps * eps;
  for (const auto& p : a) {
    const Eigen::Vector3d q = T * p;
    const auto o = overlap.nearest(q);
    if (!o || o->squared_distance > eps2) continue;
    ++counted;
    const auto n = tree_b.nearest(q);
    if (n && n->squared_distance <= eps2) ++repeated;
  }
}

std::vector<Eigen::Vector3d> random_points(const cloud::PointCloud& c, std::size_t n, std::mt19937& rng) {
  std::vector<Eigen::Vector3d> out;
  if (c.empty()) return out;
  std::uniform_int_distribution<std::size_t> pick(0, c.size() - 1);
  for (std::size_t i = 0; i < n; ++i) out.push_back(c.points[pick(rng)]);
  return out;
}

}  // namespace

Repeatability repeatability(const Keypoints& a, const Keypoints& b, const SE3& T_b_a, const cloud::PointCloud& cloud_a,
                            const cloud::PointCloud& cloud_b, const QualityConfig& config) {
  if (config.random_trials < 1) throw Error("repeatability: random_trials must be ≥ 1");
  Repeatability r;
  const cloud::KdTree overlap(cloud_b.points);
  repeat_rate(a.points, b.points, T_b_a, overlap, config.epsilon, r.counted, r.repeated);
  r.raw = r.counted > 0 ? static_cast<double>(r.repeated) / static_cast<double>(r.counted) : 0.0;
  std::mt19937 rng(config.seed);
  double chance_sum = 0.0;
  for (int t = 0; t < config.random_trials; ++t) {
    std::size_t counted = 0, repeated = 0;
    repeat_rate(random_points(cloud_a, a.size(), rng), random_points(cloud_b, b.size(), rng), T_b_a, overlap,
                config.epsilon, counted, repeated);
    chance_sum += counted > 0 ? static_cast<double>(repeated) / static_cast<double>(counted) : 0.0;
  }
  r.chance = chance_sum / config.random_trials;
  r.corrected = r.chance < 1.0 ? (r.raw - r.chance) / (1.0 - r.chance) : 0.0;
  return r;
}

MatchPrecision match_precision(const Keypoints& a, const Keypoints& b, const SE3& T_b_a, const QualityConfig& config) {
  MatchPrecision m;
  if (a.empty() || b.empty()) return m;
  if (a.descriptors.rows() != static_cast<Eigen::Index>(a.size()) ||
      b.descriptors.rows() != static_cast<Eigen::Index>(b.size()) || a.descriptors.cols() != b.descriptors.cols()) {
    throw Error("match_precision: descriptors missing or of different widths (" + std::to_string(a.descriptors.cols()) +
                " vs " + std::to_string(b.descriptors.cols()) + ")");
  }
  std::vector<Eigen::Index> valid_b;
  for (Eigen::Index j = 0; j < b.descriptors.rows(); ++j) {
    if (b.descriptors.row(j).squaredNorm() > 0.f) valid_b.push_back(j);
  }
  if (valid_b.empty()) return m;
  const double eps2 = config.epsilon * config.epsilon;
  for (Eigen::Index i = 0; i < a.descriptors.rows(); ++i) {
    if (!(a.descriptors.row(i).squaredNorm() > 0.f)) continue;
    float best = std::numeric_limits<float>::infinity();
    Eigen::Index best_j = valid_b.front();
    for (Eigen::Index j : valid_b) {
      const float d = (a.descriptors.row(i) - b.descriptors.row(j)).squaredNorm();
      if (d < best) {
        best = d;
        best_j = j;
      }
    }
    ++m.matches;
    const Eigen::Vector3d q = T_b_a * a.points[static_cast<std::size_t>(i)];
    if ((q - b.points[static_cast<std::size_t>(best_j)]).squaredNorm() <= eps2) ++m.correct;
  }
  m.precision = m.matches > 0 ? static_cast<double>(m.correct) / static_cast<double>(m.matches) : 0.0;
  return m;
}

}  // namespace fednav::features
