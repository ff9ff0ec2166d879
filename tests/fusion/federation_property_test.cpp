// Carlson's federated filter against the centralised filter in the linear-Gaussian case:
// - fusion-reset (P_i = β_i⁻¹ P_g, Q_i = β_i⁻¹ Q after every fusion) equals the centralised
//   filter exactly, with process noise;
// - no-reset equals it exactly when there is no process noise (the local information then
//   propagates linearly and sums); with process noise it does not (it double-counts the prior).
#include <fednav/fusion/main_filter.hpp>
#include <fednav/fusion/sub_filter.hpp>

#include "support/random.hpp"

#include <gtest/gtest.h>

#include <random>

namespace fednav::fusion {
namespace {

struct LinearSystem {
  Eigen::MatrixXd Phi, Q, P0;
  std::vector<Eigen::MatrixXd> H, R;
};

LinearSystem make_system(bool process_noise) {
  LinearSystem s;
  s.Phi.resize(4, 4);
  s.Phi << 1, 0.1, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.1, 0, 0, -0.05, 0.98;
  s.Q = process_noise ? Eigen::MatrixXd(Eigen::Vector4d(1e-4, 2e-3, 1e-4, 3e-3).asDiagonal())
                      : Eigen::MatrixXd::Zero(4, 4);
  s.P0 = Eigen::Vector4d(1.0, 0.5, 2.0, 0.3).asDiagonal();
  Eigen::MatrixXd H1(2, 4), H2(2, 4);
  H1 << 1, 0, 0, 0, 0, 0, 1, 0;    // "LiDAR": positions
  H2 << 0, 1, 0, 0, 0, 0.3, 0, 1;  // "VO": velocities
  s.H = {H1, H2};
  s.R = {Eigen::Matrix2d::Identity() * 0.04, Eigen::Matrix2d(Eigen::Vector2d(0.01, 0.02).asDiagonal())};
  return s;
}

void run_comparison(bool process_noise, bool reset, double tolerance, bool expect_equal) {
  const LinearSystem sys = make_system(process_noise);
  const std::vector<double> beta = {0.3, 0.7};
  SubFilter central(4, {}, sys.P0);
  std::vector<SubFilter> local;
  for (double b : beta) local.emplace_back(4, GaussMarkovStates{}, sys.P0 / b);
  const auto main =
      make_main_filter(reset ? MainFilterMode::kClassic : MainFilterMode::kClassicNoReset, MainFilterConfig{0.3});
  std::mt19937 rng(42);
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::Vector4d truth(0.5, -0.2, 1.0, 0.1);
  double max_dx = 0.0, max_dP = 0.0;
  for (int k = 0; k < 200; ++k) {
    truth = sys.Phi * truth;
    central.predict(sys.Phi, sys.Q, 1.0, 0.1);
    for (std::size_t i = 0; i < local.size(); ++i) local[i].predict(sys.Phi, sys.Q, 1.0 / beta[i], 0.1);
    std::vector<LinearMeasurement> meas;
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector2d noise = test::draw2(N, rng);
      meas.push_back({sys.H[i] * truth + sys.R[i].llt().matrixL() * noise, sys.H[i], sys.R[i]});
      central.update(meas.back(), 0.0);
      local[i].update(meas.back(), 0.0);
    }
    const FusedEstimate fused = main->fuse({{SubFilterKind::kLidar, local[0].common_x(), local[0].common_P(), 1.0},
                                            {SubFilterKind::kVisual, local[1].common_x(), local[1].common_P(), 1.0}});
    EXPECT_NEAR(fused.beta[0], 0.3, 1e-15);
    if (fused.reset) {
      for (std::size_t i = 0; i < local.size(); ++i) local[i].reset_common(fused.x, fused.P, 1.0 / beta[i]);
    }
    max_dx = std::max(max_dx, (fused.x - central.common_x()).norm());
    max_dP = std::max(max_dP, (fused.P - central.common_P()).norm());
  }
  if (expect_equal) {
    EXPECT_LT(max_dx, tolerance);
    EXPECT_LT(max_dP, tolerance);
  } else {
    EXPECT_GT(max_dP, 1e-4);
  }
}

TEST(FederationProperty, FusionResetEqualsCentralisedWithProcessNoise) { run_comparison(true, true, 1e-9, true); }

TEST(FederationProperty, NoResetEqualsCentralisedWithoutProcessNoise) { run_comparison(false, false, 1e-9, true); }

TEST(FederationProperty, NoResetIsNotOptimalWithProcessNoise) { run_comparison(true, false, 0.0, false); }

TEST(FederationProperty, ResetKeepsLocalStatesConditionallyConsistent) {
  // A common state c and a local state l with correlation: replacing c's marginal must keep the
  // joint covariance PD and move l along the regression G = P_lc / P_cc.
  Eigen::Matrix2d P;
  P << 1.0, 0.6, 0.6, 1.0;
  GaussMarkovStates local;
  local.tau = {0.0};
  local.sigma = {1.0};
  SubFilter f(1, local, Eigen::MatrixXd::Identity(1, 1));
  f.reset_common(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Identity(1, 1));
  // set the correlated joint state through a measurement of c − l (couples the two)
  LinearMeasurement m{Eigen::VectorXd::Constant(1, 0.5), Eigen::RowVector2d(1.0, -1.0),
                      Eigen::MatrixXd::Constant(1, 1, 0.5)};
  f.update(m, 0.0);
  const Eigen::Vector2d x = f.filter().x();
  const Eigen::Matrix2d Pj = f.filter().P();
  const double G = Pj(1, 0) / Pj(0, 0);
  f.reset_common(Eigen::VectorXd::Constant(1, 1.0), Eigen::MatrixXd::Constant(1, 1, 0.1));
  EXPECT_NEAR(f.filter().x()[1], x[1] + G * (1.0 - x[0]), 1e-12);
  EXPECT_NEAR(f.filter().P()(0, 0), 0.1, 1e-12);
  EXPECT_NEAR(f.filter().P()(1, 0), G * 0.1, 1e-12);
  EXPECT_NEAR(f.filter().P()(1, 1), Pj(1, 1) - G * G * Pj(0, 0) + G * G * 0.1, 1e-12);
  EXPECT_GT(f.filter().P().determinant(), 0.0);
}

}  // namespace
}  // namespace fednav::fusion
