// The hybrid main filter (corrected eqs. 18–19), the weighted least-squares innovation scale that
// drives it, the use of degenerate LiDAR fixes along their constrained directions, and fixes
// compared with the INS at their own time.
#include "fusion/synthetic_scenario.hpp"

#include <fednav/core/error.hpp>
#include <fednav/fusion/chi_square.hpp>
#include <fednav/fusion/health_monitor.hpp>
#include <fednav/fusion/main_filter.hpp>
#include <fednav/fusion/sub_filter.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace fednav::fusion {
namespace {

using enum SubFilterKind;

LocalEstimate estimate(SubFilterKind id, const Eigen::Vector2d& x, const Eigen::Matrix2d& P, double scale = 1.0) {
  LocalEstimate e;
  e.id = id;
  e.x = x;
  e.P = P;
  e.innovation_scale = scale;
  return e;
}

TEST(HybridMainFilter, ConsistentSubFiltersFuseByMinimumVariance) {
  const auto hybrid = make_main_filter(MainFilterMode::kHybrid, {});
  const auto classic = make_main_filter(MainFilterMode::kClassic, {});
  Eigen::Matrix2d P1, P2;
  P1 << 1.0, 0.3, 0.3, 0.5;
  P2 << 0.2, -0.05, -0.05, 2.0;
  const std::vector<LocalEstimate> in = {estimate(kLidar, {1.0, -1.0}, P1), estimate(kVisual, {0.5, 2.0}, P2)};
  const FusedEstimate h = hybrid->fuse(in);
  const FusedEstimate c = classic->fuse(in);
  EXPECT_LT((h.x - c.x).norm(), 1e-12);  // a = P_g P₁⁻¹, b = P_g P₂⁻¹, a + b = I
  EXPECT_LT((h.P - c.P).norm(), 1e-12);
  EXPECT_TRUE(h.reset);
  EXPECT_NEAR(h.beta[0] + h.beta[1], 1.0, 1e-12);
  // β are the information shares tr(a_i)/n
  const Eigen::Matrix2d a = c.P * P1.inverse();
  EXPECT_NEAR(h.beta[0], a.trace() / 2.0, 1e-9);
}

TEST(HybridMainFilter, AnInconsistentSubFilterLosesWeight) {
  const auto hybrid = make_main_filter(MainFilterMode::kHybrid, {});
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  const FusedEstimate equal = hybrid->fuse({estimate(kLidar, {0.0, 0.0}, I), estimate(kVisual, {1.0, 1.0}, I)});
  const FusedEstimate skewed = hybrid->fuse({estimate(kLidar, {0.0, 0.0}, I, 4.0), estimate(kVisual, {1.0, 1.0}, I)});
  EXPECT_NEAR(equal.x[0], 0.5, 1e-12);
  EXPECT_NEAR(skewed.x[0], 0.8, 1e-12);  // weights 1/4 : 1
  EXPECT_NEAR(skewed.beta[0], 0.2, 1e-12);
  // a scale below one (over-dispersed by chance the other way) is not used to sharpen a sub-filter
  const FusedEstimate low = hybrid->fuse({estimate(kLidar, {0.0, 0.0}, I, 0.25), estimate(kVisual, {1.0, 1.0}, I)});
  EXPECT_NEAR(low.x[0], 0.5, 1e-12);
}

// Two sub-filters that know different states: the first the position (state 0) only, the second
// everything else (states 1-3) well. β from the shares of every state gives the first 1/4 of the
// prior whatever it knows; from the shares of the position it gets what it holds of the position.
TEST(HybridMainFilter, DynamicFactorsAreSharesOfThePositionInformation) {
  const auto local = [](SubFilterKind id, const Eigen::Vector4d& sigma) {
    LocalEstimate e;
    e.id = id;
    e.x = Eigen::Vector4d::Zero();
    e.P = sigma.array().square().matrix().asDiagonal();
    return e;
  };
  const std::vector<LocalEstimate> in = {local(kLidar, {0.1, 10.0, 10.0, 10.0}),
                                         local(kVisual, {1.0, 0.01, 0.01, 0.01})};
  MainFilterConfig config;
  config.min_beta = 0.0;
  const FusedEstimate all = make_main_filter(MainFilterMode::kHybrid, config)->fuse(in);
  const FusedEstimate position = make_main_filter(MainFilterMode::kHybrid, config, {0})->fuse(in);
  const double share_lidar = (1.0 / 0.01) / (1.0 / 0.01 + 1.0);  // of the position information
  EXPECT_NEAR(position.beta[0], share_lidar, 1e-9);
  EXPECT_NEAR(position.beta[0] + position.beta[1], 1.0, 1e-12);
  EXPECT_LT(all.beta[0], 0.26);                   // (0.99 + 3 x 1e-6) / 4: starved
  EXPECT_LT((all.x - position.x).norm(), 1e-12);  // the fused estimate itself does not change
  EXPECT_LT((all.P - position.P).norm(), 1e-12);
  EXPECT_THROW((void)make_main_filter(MainFilterMode::kHybrid, config, {4})->fuse(in), Error);
}

TEST(HealthMonitor, InnovationScaleIsAWeightedLeastSquaresEstimateBeyondChance) {
  HealthMonitor consistent;
  for (int k = 0; k < 10; ++k) consistent.record(7.0, 7);  // NIS = m: a consistent filter
  EXPECT_DOUBLE_EQ(consistent.innovation_scale(0.8, 0.99), 1.0);
  EXPECT_DOUBLE_EQ(HealthMonitor().innovation_scale(0.8, 0.99), 1.0);  // no innovations yet

  // the estimate is ŝ = Σ w NIS / Σ w m divided by the consistency allowance χ²_p(ν)/ν
  // (redundant = false: the windowed test does not exclude and clear the window)
  HealthMonitor large;
  for (int k = 0; k < 10; ++k) large.record(70.0, 7, false);
  double sw = 0.0, sw2 = 0.0, w = 1.0;
  for (int k = 0; k < 10; ++k, w *= 0.8) {
    sw += w * 7.0;
    sw2 += w * w * 7.0;
  }
  const double nu = sw * sw / sw2;
  EXPECT_NEAR(large.innovation_scale(0.8, 0.99), 10.0 / (chi_square_quantile(0.99, nu) / nu), 1e-2);

  // recent innovations weigh more: a fault that is ending scores lower than one that is starting
  HealthMonitor ending, starting;
  for (int k = 0; k < 10; ++k) {
    ending.record(k < 5 ? 100.0 : 7.0, 7, false);
    starting.record(k < 5 ? 7.0 : 100.0, 7, false);
  }
  EXPECT_GT(starting.innovation_scale(0.8, 0.99), 2.0 * ending.innovation_scale(0.8, 0.99));
  EXPECT_GT(ending.innovation_scale(0.8, 0.99), 1.0);
}

TEST(SubFilter, LocalStatesKeepTheirOwnProcessNoise) {
  // the information-sharing factor splits the common process noise only: the local states (the
  // LiDAR's drift, the VO scale) are not shared, so their driving noise is not inflated by 1/β.
  GaussMarkovStates local;
  local.tau = {10.0};
  local.sigma = {1.0};
  local.initial_sigma = {0.0};
  const Eigen::MatrixXd P0 = Eigen::MatrixXd::Identity(2, 2);
  SubFilter f(2, local, P0);
  const double p_local0 = f.filter().P()(2, 2);
  f.predict(Eigen::MatrixXd::Identity(2, 2), 0.1 * Eigen::MatrixXd::Identity(2, 2), 4.0, 1.0);
  Eigen::VectorXd phi, q;
  local.discretize(1.0, phi, q);
  EXPECT_NEAR(f.filter().P()(2, 2), phi[0] * phi[0] * p_local0 + q[0], 1e-12);
  EXPECT_NEAR(f.filter().P()(0, 0), 1.0 + 4.0 * 0.1, 1e-12);  // common block: Q/β
}

TEST(SubFilter, RestartedLocalStatesForgetTheirEstimateAndCorrelations) {
  GaussMarkovStates local;
  local.tau = {10.0, 20.0};
  local.sigma = {0.5, 0.3};
  SubFilter f(2, local, Eigen::MatrixXd::Identity(2, 2));
  // a measurement of common state 0 plus local state 0 correlates them and moves both
  LinearMeasurement m;
  m.z = Eigen::VectorXd::Constant(1, 1.0);
  m.H = Eigen::MatrixXd::Zero(1, 4);
  m.H(0, 0) = 1.0;
  m.H(0, 2) = 1.0;
  m.R = Eigen::MatrixXd::Constant(1, 1, 0.01);
  ASSERT_TRUE(f.update(m, 0.0).applied);
  ASSERT_NE(f.filter().P()(0, 2), 0.0);
  const Eigen::VectorXd x_common = f.filter().x().head(2);
  const Eigen::Matrix2d P_common = f.filter().P().topLeftCorner(2, 2);
  f.restart_local(0, Eigen::Vector2d(0.5, 0.3));
  EXPECT_EQ(f.filter().x().tail(2), Eigen::Vector2d::Zero());
  EXPECT_EQ(f.filter().P().bottomRightCorner(2, 2), Eigen::Vector2d(0.25, 0.09).asDiagonal().toDenseMatrix());
  EXPECT_EQ(f.filter().P().topRightCorner(2, 2), Eigen::Matrix2d::Zero());
  EXPECT_EQ(f.filter().P().bottomLeftCorner(2, 2), Eigen::Matrix2d::Zero());
  EXPECT_EQ(f.filter().x().head(2), x_common);  // the common states keep what they learnt
  EXPECT_EQ(f.filter().P().topLeftCorner(2, 2), P_common);
  EXPECT_THROW(f.restart_local(1, Eigen::Vector2d(1.0, 1.0)), Error);
}

TEST(SubFilter, ResynchronisedLocalStatesKeepWhatTheyKnew) {
  // An excluded sub-filter is resynchronised to the others' solution, which says nothing about
  // its sensor's errors: its local states keep mean, covariance and correlation, and are not
  // inflated with a far less certain common block (reset_common's regression would: a LiDAR
  // filter resynchronised to a VO-only position σ of 1 m came back with X_L as uncertain).
  GaussMarkovStates local;
  local.tau = {100.0};
  local.sigma = {0.1};
  SubFilter f(1, local, Eigen::MatrixXd::Identity(1, 1) * 0.01);
  LinearMeasurement m;  // z = δp − X_L (a LiDAR position row): correlates the two
  m.z = Eigen::VectorXd::Constant(1, 0.05);
  m.H = Eigen::MatrixXd::Zero(1, 2);
  m.H(0, 0) = 1.0;
  m.H(0, 1) = -1.0;
  m.R = Eigen::MatrixXd::Constant(1, 1, 1e-4);
  ASSERT_TRUE(f.update(m, 0.0).applied);
  const double x_local = f.filter().x()[1];
  const double p_local = f.filter().P()(1, 1);
  const double p_cross = f.filter().P()(0, 1);
  ASSERT_GT(p_cross, 0.0);
  SubFilter regressed = f;
  const Eigen::VectorXd x_c = Eigen::VectorXd::Constant(1, 0.5);
  const Eigen::MatrixXd P_c = Eigen::MatrixXd::Constant(1, 1, 1.0);  // far less certain than its own
  f.resynchronise_common(x_c, P_c, 2.0);
  EXPECT_EQ(f.filter().x()[0], 0.5);
  EXPECT_EQ(f.filter().P()(0, 0), 2.0);
  EXPECT_EQ(f.filter().x()[1], x_local);
  EXPECT_EQ(f.filter().P()(1, 1), p_local);
  EXPECT_EQ(f.filter().P()(0, 1), p_cross);
  regressed.reset_common(x_c, P_c, 2.0, true);
  EXPECT_GT(regressed.filter().P()(1, 1), 10.0 * p_local);  // what the resynchronisation avoids
  // a common block more certain than the correlation allows: the correlation is dropped
  f.resynchronise_common(x_c, Eigen::MatrixXd::Constant(1, 1, 1e-8), 1.0);
  EXPECT_EQ(f.filter().P()(0, 1), 0.0);
  EXPECT_EQ(f.filter().P()(1, 1), p_local);
  EXPECT_EQ(f.filter().x()[1], x_local);
}

synthetic::RunErrors run(const synthetic::Config& c, const NavigatorConfig& nc,
                         std::vector<Health>* lidar_health = nullptr) {
  const synthetic::Scenario sc = synthetic::make_scenario(c);
  FederatedNavigator nav(nc, sc.initial);
  synthetic::RunErrors e = synthetic::run(nav, sc);
  if (lidar_health) {
    for (const FixReport& r : e.lidar_reports) lidar_health->push_back(r.health);
  }
  return e;
}

TEST(Navigator, DegenerateLidarFixesAreUsedAlongTheirConstrainedDirections) {
  synthetic::Config c;
  c.duration = 60.0;
  c.seed = 3;
  c.lidar_model = synthetic::LidarModel::kOdometry;
  c.lidar_degenerate = {25.0, 10.0};  // slides 2 m along x, for good
  NavigatorConfig nc = synthetic::matching_config(c, MainFilterMode::kHybrid);
  std::vector<Health> health;
  const auto inflate = run(c, nc, &health);
  std::size_t updated = 0, during = 0;
  for (std::size_t i = 0; i < inflate.lidar_reports.size(); ++i) {
    const double t = 0.1 * static_cast<double>(i + 1);
    if (!c.lidar_degenerate.contains(t)) continue;
    ++during;
    updated += inflate.lidar_reports[i].outcome == FixOutcome::kUpdated;
  }
  EXPECT_GT(during, 90u);
  EXPECT_GT(updated, during * 9 / 10);  // the degenerate fixes still update (heading, the other axis)
  EXPECT_EQ(health.back(), Health::kHealthy);
  // the permanent 2 m slide of the odometry does not reach the fused position
  EXPECT_LT(synthetic::percentile(inflate.horizontal, 1.0), 0.4);
  // dropping the fixes instead: the LiDAR is excluded for the spell, but its X_L uncertainty grows
  // along the slide as when the fixes are used, so after the spell the sub-filter takes the 2 m
  // offset into X_L and passes the re-admission test (without that growth its output stayed 2 m
  // off and it was never re-admitted)
  nc.lidar.degenerate_handling = DegeneracyHandling::kDrop;
  std::vector<Health> dropped;
  const auto drop = run(c, nc, &dropped);
  EXPECT_EQ(dropped.back(), Health::kHealthy);
  EXPECT_LT(synthetic::percentile(drop.horizontal, 1.0), 0.4);
}

// A corridor where the odometry holds its constant-velocity guess along the axis while the robot
// slows down: relative to the truth it slides at 1 m/s (0.2 m/s of the scenario + 0.8 m/s), 10 m
// over the spell, kept for good. Its own velocity says so along the axis, so v_slide covers the
// slide and the INS carries the position along x; with v_slide = the configured 0.3 m/s alone the
// fixes drag the fused position along (0.55 m here).
TEST(Navigator, DegenerateLidarHoldingItsOwnVelocityDoesNotDragTheFusedPosition) {
  synthetic::Config c;
  c.duration = 60.0;
  c.seed = 4;
  c.lidar_model = synthetic::LidarModel::kOdometry;
  c.lidar_degenerate = {25.0, 10.0};
  synthetic::Scenario sc = synthetic::make_scenario(c);
  constexpr double kHeld = 0.8;  // m/s, the guess held beyond the scenario's own 0.2 m/s slide
  for (LidarFix& f : sc.lidar) {
    const double inside = std::clamp(f.time - c.lidar_degenerate.start, 0.0, c.lidar_degenerate.duration);
    f.p_nav.x() += kHeld * inside;
    if (c.lidar_degenerate.contains(f.time)) f.v_nav.x() += kHeld;
  }
  const NavigatorConfig nc = synthetic::matching_config(c, MainFilterMode::kClassic);
  FederatedNavigator nav(nc, sc.initial);
  const synthetic::RunErrors e = synthetic::run(nav, sc);
  EXPECT_LT(synthetic::percentile(e.horizontal, 1.0), 0.3);  // v_slide = 0.3 m/s alone: 0.55 m
  EXPECT_EQ(nav.health(SubFilterKind::kLidar), Health::kHealthy);
}

// Largest horizontal error after the first second of a scenario.
double max_error_after_1s(const synthetic::Scenario& sc, const NavigatorConfig& nc) {
  FederatedNavigator nav(nc, sc.initial);
  const synthetic::RunErrors e = synthetic::run(nav, sc);
  double worst = 0.0;
  for (std::size_t k = 200; k < e.horizontal.size(); ++k) worst = std::max(worst, e.horizontal[k]);
  for (const FixReport& r : e.lidar_reports) EXPECT_EQ(r.outcome, FixOutcome::kUpdated);
  return worst;
}

TEST(Navigator, FixesAreComparedWithTheInsAtTheirOwnTime) {
  // perfect IMU and error-free fixes stamped 3.5 ms before the IMU sample they arrive with, a filter
  // that trusts them to 0.1 mm: the INS moved back to each fix's time agrees with them, while fixes
  // taken at the INS time would hold the solution 3.5 ms behind (1.2 mm at 0.35 m/s).
  synthetic::Config c;
  c.path = synthetic::Path::kCircle;
  c.duration = 6.0;
  c.imu_noise = false;
  c.lidar_pos_drift = c.lidar_vel_drift = c.lidar_att_drift = 0.0;
  c.lidar_pos_noise = c.lidar_vel_noise = c.lidar_att_noise = 0.0;
  c.fix_time_offset = 0.0035;
  NavigatorConfig nc = synthetic::matching_config(c, MainFilterMode::kCentralized);
  nc.use_visual = false;
  nc.lidar.position_drift_sigma = nc.lidar.velocity_drift_sigma = nc.lidar.attitude_drift_sigma = 1e-6;
  nc.lidar.position_noise = 1e-4;
  nc.lidar.velocity_noise = 1e-4;
  nc.lidar.attitude_noise = 1e-5;
  nc.faults.gate_probability = 0.0;
  const synthetic::Scenario sc = synthetic::make_scenario(c);
  EXPECT_LT(max_error_after_1s(sc, nc), 1e-5);
  // the same fixes stamped with their arrival time (the IMU sample after them): 3.5 ms behind
  synthetic::Scenario late = sc;
  for (LidarFix& f : late.lidar) f.time += c.fix_time_offset;
  EXPECT_GT(max_error_after_1s(late, nc), 1e-3);
}

}  // namespace
}  // namespace fednav::fusion
