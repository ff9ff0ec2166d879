#include <fednav/core/error.hpp>
#include <fednav/registration/ransac.hpp>

#include "synthetic_scenes.hpp"

#include <gtest/gtest.h>

#include <random>

namespace fednav::registration {
namespace {

struct Problem {
  std::vector<Eigen::Vector3d> source, target;
  std::vector<Correspondence> matches;
};

// n keypoints spread over a 20 m cube, moved by T with noise; a fraction of the matches wrong.
Problem make_problem(const SE3& T, std::size_t n, double outlier_fraction, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::uniform_int_distribution<std::size_t> any(0, n - 1);
  Problem p;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d x(u(rng), u(rng), u(rng));
    p.source.push_back(x);
    p.target.push_back(T * x + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  const auto wrong = static_cast<std::size_t>(outlier_fraction * static_cast<double>(n));
  for (std::size_t i = 0; i < n; ++i) p.matches.push_back({i, i < wrong ? any(rng) : i, 0.0});
  return p;
}

TEST(Ransac, RecoversTheMotionWithManyWrongMatches) {
  const SE3 T(SO3::rot_z(2.5) * SO3::rot_x(0.1), {1.0, 1.0, 0.2});
  for (double outliers : {0.0, 0.5, 0.8}) {
    const Problem p = make_problem(T, 200, outliers, 7);
    const RegistrationResult r = ransac_rigid(p.source, p.target, p.matches);
    ASSERT_TRUE(r.converged) << r.failure_reason;
    EXPECT_LT(test::rotation_error_deg(r.T_target_source, T), 0.2) << outliers;
    EXPECT_LT(test::translation_error(r.T_target_source, T), 0.05) << outliers;
    EXPECT_GE(r.num_inliers, static_cast<std::size_t>(0.9 * (1.0 - outliers) * 200)) << outliers;
    EXPECT_LT(r.rmse, 0.1);
  }
}

TEST(Ransac, SameSeedSameResult) {
  const Problem p = make_problem(SE3(SO3::rot_z(1.0), {0.5, 0.0, 0.0}), 150, 0.7, 9);
  RansacConfig config;
  config.seed = 123;
  const auto a = ransac_rigid(p.source, p.target, p.matches, config);
  const auto b = ransac_rigid(p.source, p.target, p.matches, config);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.num_inliers, b.num_inliers);
  EXPECT_TRUE(a.T_target_source.matrix().isApprox(b.T_target_source.matrix(), 0.0));
}

TEST(Ransac, AdaptiveCountStopsEarlyOnCleanData) {
  const Problem p = make_problem(SE3(SO3::rot_z(0.3), {0.0, 1.0, 0.0}), 100, 0.0, 11);
  const auto r = ransac_rigid(p.source, p.target, p.matches);
  ASSERT_TRUE(r.converged);
  EXPECT_LT(r.iterations, 100);
}

TEST(Ransac, FailsWithoutConsensusOrMatches) {
  Problem p = make_problem(SE3(), 100, 1.0, 13);  // every match random
  // Random matches: scramble the target so that no rigid motion explains them.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (auto& q : p.target) q = {u(rng), u(rng), u(rng)};
  RansacConfig config;
  config.min_inliers = 10;
  config.max_iterations = 3000;
  const auto r = ransac_rigid(p.source, p.target, p.matches, config);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.failure, Failure::no_consensus);
  EXPECT_FALSE(r.failure_reason.empty());

  const std::vector<Correspondence> two = {{0, 0, 0.0}, {1, 1, 0.0}};
  const auto few = ransac_rigid(p.source, p.target, two);
  EXPECT_EQ(few.failure, Failure::too_few_matches);
  EXPECT_THROW((void)ransac_rigid(p.source, p.target, {{0, 1000, 0.0}}), Error);
}

}  // namespace
}  // namespace fednav::registration
