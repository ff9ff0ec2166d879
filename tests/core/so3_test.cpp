#include <fednav/core/so3.hpp>

#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace fednav {
namespace {

std::vector<Eigen::Vector3d> sample_rotation_vectors() {
  std::vector<Eigen::Vector3d> out = {Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d(1e-10, 0, 0),
                                      Eigen::Vector3d(0, 1e-6, -2e-6),
                                      Eigen::Vector3d(0.3, -0.2, 0.1),
                                      Eigen::Vector3d(0, 0, std::numbers::pi - 1e-9),
                                      Eigen::Vector3d(1, 1, 1).normalized() * (std::numbers::pi - 1e-6)};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    Eigen::Vector3d v(u(rng), u(rng), u(rng));
    out.push_back(v.normalized() * std::abs(u(rng)) * (std::numbers::pi - 1e-3));
  }
  return out;
}

TEST(SO3, ExpLogRoundTripNearZeroAndPi) {
  for (const auto& w : sample_rotation_vectors()) {
    const Eigen::Vector3d back = SO3::exp(w).log();
    EXPECT_LT((back - w).norm(), 1e-9 * std::max(1.0, w.norm())) << w.transpose();
  }
}

TEST(SO3, ExpMatchesEigenAngleAxis) {
  for (const auto& w : sample_rotation_vectors()) {
    if (w.norm() < 1e-12) continue;
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    EXPECT_LT((SO3::exp(w).matrix() - expected).norm(), 1e-12);
  }
}

TEST(SO3, HatVeeAndCrossProduct) {
  const Eigen::Vector3d a(1, -2, 3), b(0.5, 4, -1);
  EXPECT_LT((hat(a) * b - a.cross(b)).norm(), 1e-15);
  EXPECT_EQ(vee(hat(a)), a);
}

TEST(SO3, ComposeInverseAndRotate) {
  const SO3 a = SO3::exp({0.1, 0.2, -0.3});
  const SO3 b = SO3::exp({-0.4, 0.0, 0.9});
  const Eigen::Vector3d v(1, 2, 3);
  EXPECT_LT(((a * b) * v - a * (b * v)).norm(), 1e-12);
  EXPECT_LT((a * a.inverse()).log().norm(), 1e-12);
  EXPECT_LT(((a * b).matrix() - a.matrix() * b.matrix()).norm(), 1e-12);
}

TEST(SO3, InterpolationIsGeodesic) {
  const SO3 a = SO3::exp({0.1, 0.2, -0.3});
  const SO3 b = SO3::exp({0.5, -0.1, 0.4});
  EXPECT_LT((SO3::interpolate(a, b, 0.0).inverse() * a).angle(), 1e-12);
  EXPECT_LT((SO3::interpolate(a, b, 1.0).inverse() * b).angle(), 1e-12);
  const double total = (a.inverse() * b).angle();
  const SO3 mid = SO3::interpolate(a, b, 0.25);
  EXPECT_NEAR((a.inverse() * mid).angle(), 0.25 * total, 1e-12);
  EXPECT_NEAR((mid.inverse() * b).angle(), 0.75 * total, 1e-12);
}

// d/dδ log(exp(ω + δ) exp(ω)⁻¹) at 0 must equal J_l(ω); checked by central differences.
TEST(SO3, LeftAndRightJacobiansMatchFiniteDifferences) {
  const double h = 1e-6;
  for (const auto& w : sample_rotation_vectors()) {
    if (w.norm() > 3.0) continue;  // log is not smooth at π
    Eigen::Matrix3d J_left_numeric, J_right_numeric;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d d = Eigen::Vector3d::Unit(k) * h;
      J_left_numeric.col(k) =
          ((SO3::exp(w + d) * SO3::exp(w).inverse()).log() - (SO3::exp(w - d) * SO3::exp(w).inverse()).log()) / (2 * h);
      J_right_numeric.col(k) =
          ((SO3::exp(w).inverse() * SO3::exp(w + d)).log() - (SO3::exp(w).inverse() * SO3::exp(w - d)).log()) / (2 * h);
    }
    EXPECT_LT((so3_left_jacobian(w) - J_left_numeric).norm(), 1e-6) << w.transpose();
    EXPECT_LT((so3_right_jacobian(w) - J_right_numeric).norm(), 1e-6) << w.transpose();
    EXPECT_LT((so3_left_jacobian(w) * so3_left_jacobian_inverse(w) - Eigen::Matrix3d::Identity()).norm(), 1e-9);
    EXPECT_LT((so3_right_jacobian(w) * so3_right_jacobian_inverse(w) - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace fednav
