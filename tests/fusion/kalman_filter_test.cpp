#include <fednav/core/error.hpp>
#include <fednav/fusion/kalman_filter.hpp>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>
#include <limits>

namespace fednav::fusion {
namespace {

TEST(KalmanFilter, ScalarUpdateMatchesClosedForm) {
  KalmanFilter kf(Eigen::VectorXd::Constant(1, 1.0), Eigen::MatrixXd::Constant(1, 1, 4.0));
  const UpdateResult r = kf.update(Eigen::VectorXd::Constant(1, 3.0), Eigen::MatrixXd::Identity(1, 1),
                                   Eigen::MatrixXd::Constant(1, 1, 1.0));
  ASSERT_TRUE(r.applied);
  EXPECT_NEAR(kf.x()[0], 1.0 + 4.0 / 5.0 * 2.0, 1e-12);
  EXPECT_NEAR(kf.P()(0, 0), 4.0 / 5.0, 1e-12);
  EXPECT_NEAR(r.innovation.nis, 4.0 / 5.0, 1e-12);
}

TEST(KalmanFilter, JosephFormEqualsStandardFormWithOptimalGain) {
  Eigen::MatrixXd P(3, 3);
  P << 2, 0.3, 0.1, 0.3, 1, -0.2, 0.1, -0.2, 0.5;
  Eigen::MatrixXd H(2, 3);
  H << 1, 0, 1, 0, 1, 0.5;
  Eigen::MatrixXd R = Eigen::MatrixXd::Identity(2, 2) * 0.1;
  KalmanFilter kf(Eigen::VectorXd::Zero(3), P);
  kf.update(Eigen::Vector2d(0.2, -0.1), H, R);
  const Eigen::MatrixXd K = P * H.transpose() * (H * P * H.transpose() + R).inverse();
  const Eigen::MatrixXd P_std = (Eigen::MatrixXd::Identity(3, 3) - K * H) * P;
  EXPECT_LT((kf.P() - P_std).norm(), 1e-12);
  EXPECT_LT((kf.x() - K * Eigen::Vector2d(0.2, -0.1)).norm(), 1e-12);
}

TEST(KalmanFilter, PredictAppliesTransitionAndNoise) {
  KalmanFilter kf(Eigen::Vector2d(1, 2), Eigen::Matrix2d::Identity());
  Eigen::Matrix2d Phi;
  Phi << 1, 0.1, 0, 1;
  kf.predict(Phi, Eigen::Matrix2d::Identity() * 0.01);
  EXPECT_NEAR(kf.x()[0], 1.2, 1e-12);
  EXPECT_NEAR(kf.P()(0, 0), 1.0 + 0.01 + 0.01, 1e-12);
  EXPECT_NEAR(kf.P()(0, 1), 0.1, 1e-12);
}

TEST(KalmanFilter, GateRefusesOutlierAndKeepsState) {
  KalmanFilter kf(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Identity(1, 1));
  const UpdateResult r = kf.update(Eigen::VectorXd::Constant(1, 100.0), Eigen::MatrixXd::Identity(1, 1),
                                   Eigen::MatrixXd::Identity(1, 1), 10.83);
  EXPECT_TRUE(r.gated_out);
  EXPECT_FALSE(r.applied);
  EXPECT_EQ(kf.x()[0], 0.0);
  EXPECT_NEAR(r.innovation.nis, 5000.0, 1e-9);
}

TEST(KalmanFilter, NonPositiveDefiniteCovarianceIsRepairedAndReported) {
  Eigen::MatrixXd P(2, 2);
  P << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and −1
  const CovarianceCheck check = make_positive_definite(P, 1e-9);
  EXPECT_TRUE(check.repaired);
  EXPECT_NEAR(check.min_eigenvalue, -1.0, 1e-12);
  Eigen::LLT<Eigen::MatrixXd> llt(P);
  EXPECT_EQ(llt.info(), Eigen::Success);
  EXPECT_TRUE(P.allFinite());
}

TEST(KalmanFilter, PredictWithIndefiniteNoiseIsRepaired) {
  KalmanFilter kf(Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Identity(2, 2) * 1e-6);
  Eigen::MatrixXd Q(2, 2);
  Q << -1.0, 0.0, 0.0, 1.0;  // a broken process-noise matrix
  const CovarianceCheck check = kf.predict(Eigen::MatrixXd::Identity(2, 2), Q);
  EXPECT_TRUE(check.repaired);
  EXPECT_GT(kf.P().diagonal().minCoeff(), 0.0);
}

TEST(KalmanFilter, NonFiniteInputsNeverReachTheState) {
  KalmanFilter kf(Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Identity(2, 2));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const UpdateResult r =
      kf.update(Eigen::Vector2d(nan, 0.0), Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(2, 2));
  EXPECT_FALSE(r.applied);
  EXPECT_FALSE(r.innovation.valid);
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(2, 2);
  Phi(0, 1) = nan;
  EXPECT_TRUE(kf.predict(Phi, Eigen::MatrixXd::Zero(2, 2)).rejected);
  EXPECT_TRUE(kf.x().allFinite());
  EXPECT_TRUE(kf.P().allFinite());
  // a measurement noise that makes S indefinite is refused, not NaN
  const UpdateResult bad =
      kf.update(Eigen::Vector2d(1, 1), Eigen::MatrixXd::Identity(2, 2), -10.0 * Eigen::MatrixXd::Identity(2, 2));
  EXPECT_FALSE(bad.applied);
  EXPECT_TRUE(kf.P().allFinite());
}

TEST(KalmanFilter, RejectsMismatchedSizes) {
  EXPECT_THROW(KalmanFilter(Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Identity(3, 3)), Error);
}

}  // namespace
}  // namespace fednav::fusion
