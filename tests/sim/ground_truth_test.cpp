// The ground-truth spline: derivatives consistent with the pose, TurtleBot2 limits, standstill.
#include <fednav/sim/bspline.hpp>
#include <fednav/sim/ground_truth.hpp>
#include <fednav/sim/path_yaml.hpp>

#include <gtest/gtest.h>

namespace fednav::sim {
namespace {

TEST(BSpline, CardinalBasisIsAPartitionOfUnity) {
  for (int degree = 1; degree <= 5; ++degree) {
    for (double x = 0.0; x < 1.0; x += 0.1) {
      double sum = 0.0;
      for (int j = 0; j <= degree; ++j) sum += cardinal_bspline(degree, x + j);
      EXPECT_NEAR(sum, 1.0, 1e-12) << "degree " << degree;
    }
  }
}

TEST(BSpline, DerivativesMatchFiniteDifferences) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 12; ++i) points.emplace_back(std::sin(i), i * i * 0.1, std::cos(2 * i));
  const UniformBSpline s(5, 0.3, 1.0, points);
  const double e = 1e-5;
  for (double t = 1.1; t < s.t_end() - 0.1; t += 0.17) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d numeric = (s.evaluate(t + e, k) - s.evaluate(t - e, k)) / (2 * e);
      EXPECT_LT((numeric - s.evaluate(t, k + 1)).norm(), 1e-5 * (1 + numeric.norm())) << "t " << t << " k " << k;
    }
  }
}

class PathTest : public ::testing::TestWithParam<const char*> {};

TEST_P(PathTest, StatesAreConsistentAndWithinTurtleBotLimits) {
  const PathSpec path = load_path(GetParam());
  const GroundTruth truth(path.route(), path.motion);
  const double e = 1e-4;
  double max_speed = 0.0, max_yaw_rate = 0.0;
  for (double t = 0.0; t <= truth.duration(); t += 0.25) {
    const NavState s = truth.at(t);
    max_speed = std::max(max_speed, s.v_world.norm());
    max_yaw_rate = std::max(max_yaw_rate, std::abs(s.angular_velocity_body.z()));
    if (t < e || t > truth.duration() - e) continue;
    const NavState a = truth.at(t - e), b = truth.at(t + e);
    const Eigen::Vector3d v = (b.T_world_body.translation() - a.T_world_body.translation()) / (2 * e);
    EXPECT_LT((v - s.v_world).norm(), 1e-6) << "t " << t;
    const Eigen::Vector3d acc = (b.v_world - a.v_world) / (2 * e);
    EXPECT_LT((acc - s.acceleration_world).norm(), 1e-5) << "t " << t;
    // ω_body from the rotation: R(t+e) = R(t−e) exp(2e ω).
    const Eigen::Vector3d w = (a.T_world_body.rotation().inverse() * b.T_world_body.rotation()).log() / (2 * e);
    EXPECT_LT((w - s.angular_velocity_body).norm(), 1e-6) << "t " << t;
  }
  EXPECT_LE(max_speed, 0.5);
  // Nearly non-holonomic (a differential drive): little sideways velocity in the body frame.
  double max_lateral = 0.0;
  for (double t = 0.0; t <= truth.duration(); t += 0.05) {
    const NavState s = truth.at(t);
    max_lateral = std::max(max_lateral, std::abs((s.T_world_body.rotation().inverse() * s.v_world).y()));
  }
  EXPECT_LT(max_lateral, 0.02) << GetParam();
  EXPECT_GE(max_speed, 0.2);
  EXPECT_LE(max_yaw_rate, 1.01 * path.motion.limits.max_yaw_rate);  // the plan is sampled on a 5 mm grid
  // At least 5 s exactly at rest at the start and at the end.
  for (double t = 0.0; t <= 5.0; t += 0.1) {
    EXPECT_EQ(truth.at(t).v_world.norm(), 0.0);
    EXPECT_EQ(truth.at(truth.duration() - t).v_world.norm(), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(BuiltIn, PathTest, ::testing::Values("zigzag", "circle"));

TEST(GroundTruth, CircleClosesOnItself) {
  const PathSpec path = load_path("circle");
  const GroundTruth truth(path.route(), path.motion);
  const Eigen::Vector3d start = truth.at(0.0).T_world_body.translation();
  const Eigen::Vector3d end = truth.at(truth.duration()).T_world_body.translation();
  EXPECT_LT((start - end).norm(), 1e-6);
  // It went round: the far side of the circle is 2 radii away.
  EXPECT_NEAR((truth.at(truth.duration() / 2).T_world_body.translation() - start).norm(), 2 * path.radius, 0.05);
}

}  // namespace
}  // namespace fednav::sim
