// The distance-driven LiDAR drift (LidarDriftModel::kDistanceWalk, lidar_error_transition): a
// standing robot's odometry does not drift, a moving one's heading walk makes its position error
// grow like d^1.5 through the kinematics, and the paper's time-driven model stays the default.
#include "fusion/synthetic_scenario.hpp"

#include <fednav/core/error.hpp>
#include <fednav/fusion/measurements.hpp>
#include <fednav/fusion/sub_filter.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace fednav::fusion {
namespace {

LidarErrorConfig distance_config() {
  LidarErrorConfig c;
  c.drift_model = LidarDriftModel::kDistanceWalk;
  c.position_walk = 0.05;
  c.heading_walk = 0.0015;
  c.velocity_drift_sigma = 0.002;
  return c;
}

// Variances of X_L's position and heading states after `steps` predictions of dt at rest.
Eigen::VectorXd lidar_variances_at_rest(const LidarErrorConfig& config, int steps, double dt) {
  const InsLayout L = make_ins_layout(ins::ErrorModelKind::k12);
  const Eigen::MatrixXd P0 = Eigen::MatrixXd::Identity(L.size, L.size) * 1e-4;
  SubFilter f(L.size, lidar_error_states(L, config), P0);
  const Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(L.size, L.size);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(L.size, L.size);
  const Eigen::Vector3d still = Eigen::Vector3d::Zero();
  for (int k = 0; k < steps; ++k) {
    const LocalTransition t = lidar_error_transition(L, config, still, 0.0, still, dt);
    (void)f.predict(Phi, Q, 1.0, dt, t);
  }
  const Eigen::VectorXd d = f.filter().P().diagonal().tail(7);
  Eigen::VectorXd out(3);
  out << d[0], d[1], d[4];  // δp_E, δp_N, δψ
  return out;
}

TEST(LidarDrift, AStandingOdometryDoesNotDrift) {
  const Eigen::VectorXd before = lidar_variances_at_rest(distance_config(), 0, 0.1);
  const Eigen::VectorXd after = lidar_variances_at_rest(distance_config(), 600, 0.1);  // 60 s still
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(after[i], before[i], 1e-12 * before[i]) << i;
  // the paper's time-driven model lets it drift all the same: from 0.1 σ to 0.8 σ in 60 s
  LidarErrorConfig paper = distance_config();
  paper.drift_model = LidarDriftModel::kTimeGaussMarkov;
  const Eigen::VectorXd paper_after = lidar_variances_at_rest(paper, 600, 0.1);
  for (int i = 0; i < 3; ++i) EXPECT_GT(paper_after[i], 10.0 * before[i]) << i;
}

// Straight east at v: the heading walk turns every later metre, so the cross-track error is
// σ_ψ ∫₀ᵈ W(s) ds with variance σ_ψ² d³/3 (plus the position walk σ_p² d), correlated with δψ by
// σ_ψ² d²/2; the odometry's north velocity error is v δψ. Steps of a constant velocity are exact.
TEST(LidarDrift, AHeadingWalkGrowsThePositionErrorLikeDistanceToTheThreeHalves) {
  for (ins::ErrorModelKind kind : {ins::ErrorModelKind::k12, ins::ErrorModelKind::k15}) {
    const InsLayout L = make_ins_layout(kind);
    const int a = L.axes();
    const LidarErrorConfig c = distance_config();
    const int n = 2 * a + 3;
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
    const double v = 0.35, dt = 0.1;
    const Eigen::Vector3d vel(v, 0.0, 0.0);
    const int steps = 1000;
    for (int k = 0; k < steps; ++k) {
      const LocalTransition t = lidar_error_transition(L, c, vel * dt, v * dt, vel, dt);
      P = t.Phi * P * t.Phi.transpose() + t.Q;
    }
    const double d = v * dt * steps;  // 35 m
    const double sp2 = c.position_walk * c.position_walk, sh2 = c.heading_walk * c.heading_walk;
    const int psi = 2 * a;
    EXPECT_NEAR(P(0, 0), sp2 * d, 1e-9);                          // along-track: position walk only
    EXPECT_NEAR(P(1, 1), sp2 * d + sh2 * d * d * d / 3.0, 1e-9);  // cross-track
    EXPECT_NEAR(P(1, psi), sh2 * d * d / 2.0, 1e-9);
    EXPECT_NEAR(P(psi, psi), sh2 * d, 1e-12);
    EXPECT_NEAR(P(a + 1, a + 1), v * v * sh2 * d + c.velocity_drift_sigma * c.velocity_drift_sigma, 1e-12);
    EXPECT_NEAR(P(a + 1, psi), v * sh2 * d, 1e-12);
    EXPECT_NEAR(P(a, a), c.velocity_drift_sigma * c.velocity_drift_sigma, 1e-12);
  }
}

// A navigator on a standing robot, LiDAR fixes at its true pose: with the distance-driven drift the
// position stays as certain as the odometry's start; the time-driven model loses it while standing.
double position_sigma_growth(LidarDriftModel model, MainFilterMode mode) {
  NavigatorConfig nc;
  nc.mode = mode;
  nc.use_visual = false;
  nc.record_history = false;
  nc.lidar.drift_model = model;
  FederatedNavigator nav(nc, ins::InsState{});
  const double g = nc.strapdown.frame.gravity_constant;
  const double dt = 1.0 / 200.0;
  double at_5s = 0.0;
  for (int k = 1; k <= 200 * 60; ++k) {
    const double t = k * dt;
    ImuSample s;
    s.time = t;
    s.specific_force = Eigen::Vector3d(0.0, 0.0, g);
    (void)nav.add_imu(s);
    if (k % 20 == 0) {
      LidarFix fix;
      fix.time = t;
      (void)nav.add_lidar(fix);
    }
    if (k == 200 * 5) {
      const Eigen::MatrixXd P = nav.covariance();
      at_5s = std::sqrt(P(0, 0) + P(1, 1));
    }
  }
  const Eigen::MatrixXd P = nav.covariance();
  return std::sqrt(P(0, 0) + P(1, 1)) / at_5s;
}

TEST(LidarDrift, AStandingRobotKeepsItsPositionCertainty) {
  for (MainFilterMode mode : {MainFilterMode::kCentralized, MainFilterMode::kClassic}) {
    SCOPED_TRACE(to_string(mode));
    EXPECT_LT(position_sigma_growth(LidarDriftModel::kDistanceWalk, mode), 1.05);
    EXPECT_GT(position_sigma_growth(LidarDriftModel::kTimeGaussMarkov, mode), 2.0);
  }
}

TEST(LidarDrift, ThePapersTimeDrivenModelStaysTheDefault) {
  EXPECT_EQ(NavigatorConfig{}.lidar.drift_model, LidarDriftModel::kTimeGaussMarkov);
  synthetic::Config c;
  c.lidar_model = synthetic::LidarModel::kOdometry;
  EXPECT_EQ(synthetic::matching_config(c, MainFilterMode::kPaperWls).lidar.drift_model,
            LidarDriftModel::kTimeGaussMarkov);
  EXPECT_EQ(synthetic::matching_config(c, MainFilterMode::kHybrid).lidar.drift_model, LidarDriftModel::kDistanceWalk);
  // the time model ignores the motion: its transition is the Gauss–Markov diagonal
  const InsLayout L = make_ins_layout(ins::ErrorModelKind::k12);
  const LidarErrorConfig paper;
  const LocalTransition t =
      lidar_error_transition(L, paper, Eigen::Vector3d(1, 2, 0), 3.0, Eigen::Vector3d(4, 5, 0), 0.1);
  Eigen::VectorXd phi, q;
  lidar_error_states(L, paper).discretize(0.1, phi, q);
  EXPECT_TRUE(t.Phi.isApprox(Eigen::MatrixXd(phi.asDiagonal())));
  EXPECT_TRUE(t.Q.isApprox(Eigen::MatrixXd(q.asDiagonal())));
}

TEST(LidarDrift, RejectsADistanceModelWithoutVelocityResidual) {
  NavigatorConfig nc;
  nc.lidar = distance_config();
  nc.lidar.velocity_drift_sigma = 0.0;
  EXPECT_THROW(FederatedNavigator(nc, ins::InsState{}), Error);
  nc.lidar = distance_config();
  nc.lidar.heading_walk = -1.0;
  EXPECT_THROW(FederatedNavigator(nc, ins::InsState{}), Error);
}

}  // namespace
}  // namespace fednav::fusion
