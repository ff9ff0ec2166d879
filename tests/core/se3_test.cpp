#include <fednav/core/euler.hpp>
#include <fednav/core/se3.hpp>

#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace fednav {
namespace {

Vector6d random_twist(std::mt19937& rng, double max_angle) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector6d xi;
  xi << 5 * u(rng), 5 * u(rng), 5 * u(rng), u(rng), u(rng), u(rng);
  xi.tail<3>() = xi.tail<3>().normalized() * max_angle * std::abs(u(rng));
  return xi;
}

TEST(SE3, ExpLogRoundTrip) {
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    const Vector6d xi = random_twist(rng, std::numbers::pi - 1e-3);
    EXPECT_LT((SE3::exp(xi).log() - xi).norm(), 1e-8 * std::max(1.0, xi.norm()));
  }
  Vector6d tiny;
  tiny << 1e-3, -2e-3, 0.5, 1e-12, 0, -1e-12;
  EXPECT_LT((SE3::exp(tiny).log() - tiny).norm(), 1e-15);
}

TEST(SE3, MatrixComposeInverse) {
  std::mt19937 rng(4);
  const SE3 a = SE3::exp(random_twist(rng, 2.0));
  const SE3 b = SE3::exp(random_twist(rng, 2.0));
  EXPECT_LT(((a * b).matrix() - a.matrix() * b.matrix()).norm(), 1e-12);
  EXPECT_LT((a.inverse().matrix() - a.matrix().inverse()).norm(), 1e-12);
  const Eigen::Vector3d p(1, -1, 2);
  EXPECT_LT(((a * b) * p - a * (b * p)).norm(), 1e-12);
  EXPECT_LT((SE3(a.matrix()).matrix() - a.matrix()).norm(), 1e-12);
}

TEST(SE3, AdjointMovesTwistsAcross) {
  std::mt19937 rng(5);
  const SE3 T = SE3::exp(random_twist(rng, 2.0));
  Vector6d xi = random_twist(rng, 0.5) * 0.1;
  const SE3 lhs = T * SE3::exp(xi) * T.inverse();
  const SE3 rhs = SE3::exp(T.adjoint() * xi);
  EXPECT_LT((lhs.matrix() - rhs.matrix()).norm(), 1e-12);
}

TEST(SE3, InterpolateEndsAndMidpoint) {
  const SE3 a(SO3::rot_z(0.2), Eigen::Vector3d(1, 0, 0));
  const SE3 b(SO3::rot_z(0.6), Eigen::Vector3d(3, 2, 0));
  EXPECT_LT((SE3::interpolate(a, b, 0).matrix() - a.matrix()).norm(), 1e-12);
  EXPECT_LT((SE3::interpolate(a, b, 1).matrix() - b.matrix()).norm(), 1e-12);
  const SE3 mid = SE3::interpolate(a, b, 0.5);
  EXPECT_NEAR(to_euler_zyx(mid.rotation()).yaw, 0.4, 1e-12);
  // Constant-twist motion: the midpoint of the screw, then the same step again reaches b.
  EXPECT_LT(((mid * (a.inverse() * mid)).matrix() - b.matrix()).norm(), 1e-12);
}

TEST(Euler, RoundTripAndConvention) {
  const EulerZYX angles{0.7, -0.3, 0.2};
  const SO3 R = from_euler_zyx(angles);
  const Eigen::Matrix3d expected =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  EXPECT_LT((R.matrix() - expected).norm(), 1e-12);
  const EulerZYX back = to_euler_zyx(R);
  EXPECT_NEAR(back.yaw, 0.7, 1e-12);
  EXPECT_NEAR(back.pitch, -0.3, 1e-12);
  EXPECT_NEAR(back.roll, 0.2, 1e-12);
}

TEST(Euler, GimbalLockKeepsTheRotation) {
  const SO3 R = from_euler_zyx({0.5, std::numbers::pi / 2, 0.2});
  EXPECT_LT((from_euler_zyx(to_euler_zyx(R)).inverse() * R).angle(), 1e-6);
}

TEST(Euler, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(0.25 - 4 * std::numbers::pi), 0.25, 1e-12);
}

}  // namespace
}  // namespace fednav
