#include <fednav/registration/rigid_fit.hpp>

#include "synthetic_scenes.hpp"

#include <gtest/gtest.h>

#include <random>

namespace fednav::registration {
namespace {

std::vector<Eigen::Vector3d> random_points(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::vector<Eigen::Vector3d> pts(n);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  return pts;
}

TEST(FitRigid, RecoversKnownMotionsIncludingNearPi) {
  const std::vector<SE3> motions = {SE3(), SE3(SO3::exp({0.1, -0.2, 0.3}), {1.0, 2.0, -3.0}),
                                    SE3(SO3::rot_z(M_PI - 1e-3), {-4.0, 0.5, 0.0}),
                                    SE3(SO3::exp(Eigen::Vector3d(1.0, 1.0, 0.0).normalized() * M_PI), {0.0, 0.0, 1.0})};
  const auto source = random_points(50, 3);
  for (const SE3& T : motions) {
    std::vector<Eigen::Vector3d> target;
    for (const auto& p : source) target.push_back(T * p);
    const auto fit = fit_rigid(source, target);
    ASSERT_TRUE(fit.has_value());
    EXPECT_LT(test::rotation_error_deg(*fit, T), 1e-6);
    EXPECT_LT(test::translation_error(*fit, T), 1e-9);
  }
}

TEST(FitRigid, ThreePointsAreEnoughAndWeightsSelectPairs) {
  const SE3 T(SO3::rot_z(0.7), {1.0, -1.0, 0.5});
  std::vector<Eigen::Vector3d> source = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {5, 5, 5}};
  std::vector<Eigen::Vector3d> target;
  for (const auto& p : source) target.push_back(T * p);
  target[3] += Eigen::Vector3d(3.0, 0.0, 0.0);  // a wrong pair, given weight 0
  const auto fit = fit_rigid(source, target, {1.0, 1.0, 1.0, 0.0});
  ASSERT_TRUE(fit.has_value());
  EXPECT_LT(test::rotation_error_deg(*fit, T), 1e-6);
  EXPECT_LT(test::translation_error(*fit, T), 1e-9);
  const auto unweighted = fit_rigid(source, target);
  ASSERT_TRUE(unweighted.has_value());
  EXPECT_GT(test::translation_error(*unweighted, T), 0.1);
}

TEST(FitRigid, MirroredDataGivesARotationNotAReflection) {
  const auto source = random_points(30, 5);
  std::vector<Eigen::Vector3d> target;
  for (const auto& p : source) target.push_back({-p.x(), p.y(), p.z()});
  const auto fit = fit_rigid(source, target);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->rotation().matrix().determinant(), 1.0, 1e-9);
}

TEST(FitRigid, RejectsUnderdeterminedInput) {
  EXPECT_FALSE(fit_rigid({{0, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}}).has_value());
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  EXPECT_FALSE(fit_rigid(line, line).has_value());
  EXPECT_FALSE(fit_rigid(line, {{0, 0, 0}}).has_value());
  EXPECT_FALSE(
      fit_rigid({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0.0, 0.0, 0.0}).has_value());
}

}  // namespace
}  // namespace fednav::registration
