#include "analytic_motion.hpp"

#include <fednav/core/error.hpp>
#include <fednav/core/euler.hpp>
#include <fednav/ins/error_model.hpp>
#include <fednav/ins/strapdown.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fednav::ins {
namespace {

constexpr double kRate = 200.0;
constexpr double kPeriod = 1.0 / kRate;

double attitude_error(const SO3& a, const SO3& b) { return (a * b.inverse()).angle(); }

// Runs the INS over the analytic motion from t0 for `seconds`, starting at the truth.
Strapdown run(const test::AnalyticMotion& motion, double t0, double seconds, StrapdownConfig config = {}) {
  Strapdown ins(config, motion.state(t0));
  const int n = static_cast<int>(std::lround(seconds * kRate));
  for (int k = 0; k <= n; ++k) ins.propagate(motion.imu(t0 + k * kPeriod));
  return ins;
}

TEST(Strapdown, PerfectImuFollowsAnalyticTruthFor60s) {
  const auto motion = test::smooth_motion();
  const Strapdown ins = run(motion, 0.0, 60.0);
  const InsState truth = motion.state(60.0);
  ASSERT_NEAR(ins.state().time, 60.0, 1e-9);
  EXPECT_LT((ins.state().p_nav - truth.p_nav).norm(), 1e-3);  // measured 3e-5 m
  EXPECT_LT((ins.state().v_nav - truth.v_nav).norm(), 1e-5);
  EXPECT_LT(attitude_error(ins.state().R_nav_body, truth.R_nav_body), 1e-7);
  EXPECT_EQ(ins.stats().propagated, 12000u);
  EXPECT_EQ(ins.stats().gaps_bridged, 0u);
}

TEST(Strapdown, ConingMotionThreeSampleSchemeBeatsOneSample) {
  // Roll and pitch oscillate in quadrature at 10 Hz: a coning motion whose non-commutativity a
  // one-sample (trapezoidal rotation vector) scheme turns into attitude drift.
  test::AnalyticMotion m;
  const double w = 2.0 * M_PI * 10.0;
  m.roll = test::Wave{0.05, w, 0.0, 0.0, 0.0};
  m.pitch = test::Wave{0.05, w, M_PI / 2.0, 0.0, 0.0};
  const double seconds = 20.0;
  Strapdown ins(StrapdownConfig{}, m.state(0.0));
  SO3 one_sample = m.state(0.0).R_nav_body;
  ImuSample prev = m.imu(0.0);
  ins.propagate(prev);
  for (int k = 1; k <= static_cast<int>(seconds * kRate); ++k) {
    const ImuSample s = m.imu(k * kPeriod);
    ins.propagate(s);
    one_sample = one_sample * SO3::exp(0.5 * (prev.angular_velocity + s.angular_velocity) * kPeriod);
    prev = s;
  }
  const SO3 truth = m.state(seconds).R_nav_body;
  const double e2 = attitude_error(ins.state().R_nav_body, truth);
  const double e1 = attitude_error(one_sample, truth);
  EXPECT_GT(e1, 1e-3);  // the one-sample scheme drifts visibly
  EXPECT_LT(e2, 0.02 * e1);
}

TEST(Strapdown, AccelerometerBiasGivesHalfBTSquaredWhenStillAndLevel) {
  const double b = 0.02;  // m/s² on the body x axis, unknown to the INS
  Strapdown ins(StrapdownConfig{}, InsState{});
  const double seconds = 10.0;
  for (int k = 0; k <= static_cast<int>(seconds * kRate); ++k) {
    ImuSample s;
    s.time = k * kPeriod;
    s.specific_force = Eigen::Vector3d(b, 0.0, 9.80665);
    ins.propagate(s);
  }
  EXPECT_NEAR(ins.state().p_nav.x(), 0.5 * b * seconds * seconds, 1e-9);
  EXPECT_NEAR(ins.state().v_nav.x(), b * seconds, 1e-9);
  EXPECT_NEAR(ins.state().p_nav.z(), 0.0, 1e-9);
}

TEST(Strapdown, GyroBiasGivesHeadingDriftBiasTimesT) {
  const double eps = 1e-3;  // rad/s on the body z axis
  Strapdown ins(StrapdownConfig{}, InsState{});
  const double seconds = 30.0;
  for (int k = 0; k <= static_cast<int>(seconds * kRate); ++k) {
    ImuSample s;
    s.time = k * kPeriod;
    s.angular_velocity = Eigen::Vector3d(0.0, 0.0, eps);
    s.specific_force = Eigen::Vector3d(0.0, 0.0, 9.80665);
    ins.propagate(s);
  }
  EXPECT_NEAR(to_euler_zyx(ins.state().R_nav_body).yaw, eps * seconds, 1e-9);
  EXPECT_LT(ins.state().p_nav.norm(), 1e-9);  // heading error alone moves nothing when still
}

TEST(Strapdown, BiasEstimatesAreCompensated) {
  InsState start;
  start.accel_bias = Eigen::Vector3d(0.1, -0.2, 0.05);
  start.gyro_bias = Eigen::Vector3d(0.01, 0.02, -0.03);
  Strapdown ins(StrapdownConfig{}, start);
  for (int k = 0; k <= 1000; ++k) {
    ImuSample s;
    s.time = k * kPeriod;
    s.angular_velocity = start.gyro_bias;
    s.specific_force = Eigen::Vector3d(0.0, 0.0, 9.80665) + start.accel_bias;
    ins.propagate(s);
  }
  EXPECT_LT(ins.state().p_nav.norm(), 1e-9);
  EXPECT_LT(ins.state().R_nav_body.angle(), 1e-12);
}

TEST(Strapdown, RefusesOutOfOrderDuplicateAndNonFiniteSamples) {
  const auto motion = test::smooth_motion();
  Strapdown ins(StrapdownConfig{}, motion.state(0.0));
  EXPECT_EQ(ins.propagate(motion.imu(0.0)).outcome, StepOutcome::kStarted);
  EXPECT_TRUE(ins.propagate(motion.imu(kPeriod)).ok());
  const InsState before = ins.state();
  EXPECT_EQ(ins.propagate(motion.imu(kPeriod)).outcome, StepOutcome::kRefusedDuplicate);
  EXPECT_EQ(ins.propagate(motion.imu(0.5 * kPeriod)).outcome, StepOutcome::kRefusedOutOfOrder);
  ImuSample bad = motion.imu(2 * kPeriod);
  bad.specific_force.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ins.propagate(bad).outcome, StepOutcome::kRefusedNonFinite);
  EXPECT_EQ(ins.state().time, before.time);
  EXPECT_EQ(ins.state().p_nav, before.p_nav);
  EXPECT_EQ(ins.stats().refused_duplicate, 1u);
  EXPECT_EQ(ins.stats().refused_out_of_order, 1u);
  EXPECT_EQ(ins.stats().refused_non_finite, 1u);
  // The stream goes on after refused samples.
  EXPECT_TRUE(ins.propagate(motion.imu(2 * kPeriod)).ok());
  EXPECT_TRUE(ins.state().p_nav.allFinite());
}

TEST(Strapdown, BridgesAGapAndReportsIt) {
  // A constant-rate turn with constant specific force: the linear model is exact across the gap.
  const Eigen::Vector3d w(0.0, 0.0, 0.5);
  Strapdown ins(StrapdownConfig{}, InsState{});
  auto sample = [&](double t) {
    ImuSample s;
    s.time = t;
    s.angular_velocity = w;
    s.specific_force = Eigen::Vector3d(0.0, 0.0, 9.80665);
    return s;
  };
  ins.propagate(sample(0.0));
  ins.propagate(sample(kPeriod));
  const StepStatus st = ins.propagate(sample(kPeriod + 0.5));
  EXPECT_TRUE(st.ok());
  EXPECT_TRUE(st.gap_bridged);
  EXPECT_NEAR(st.dt, 0.5, 1e-12);
  EXPECT_EQ(ins.stats().gaps_bridged, 1u);
  EXPECT_NEAR(ins.stats().bridged_time, 0.5, 1e-12);
  EXPECT_NEAR(to_euler_zyx(ins.state().R_nav_body).yaw, 0.5 * (kPeriod + 0.5), 1e-12);
  EXPECT_FALSE(ins.propagate(sample(2 * kPeriod + 0.5)).gap_bridged);
}

TEST(Strapdown, FlagsSaturatedReadings) {
  StrapdownConfig config;
  config.gyro_range = 5.0;
  Strapdown ins(config, InsState{});
  ImuSample s;
  s.specific_force = Eigen::Vector3d(0, 0, 9.8);
  EXPECT_FALSE(ins.propagate(s).saturated);
  s.time = kPeriod;
  s.angular_velocity = Eigen::Vector3d(0, 5.0, 0);
  const StepStatus st = ins.propagate(s);
  EXPECT_TRUE(st.ok());
  EXPECT_TRUE(st.saturated);
  EXPECT_EQ(ins.stats().saturated, 1u);
}

TEST(Strapdown, RejectsInvalidConfig) {
  StrapdownConfig config;
  config.nominal_period = 0.0;
  EXPECT_THROW(Strapdown(config, InsState{}), Error);
  config = {};
  config.gap_factor = 1.0;
  EXPECT_THROW(Strapdown(config, InsState{}), Error);
}

TEST(Strapdown, CorrectionRemovesAKnownErrorInTheStatedConvention) {
  const auto motion = test::smooth_motion();
  InsState truth = motion.state(3.0);
  truth.accel_bias = Eigen::Vector3d(0.03, -0.01, 0.02);
  truth.gyro_bias = Eigen::Vector3d(-0.002, 0.001, 0.003);
  // The INS is wrong by δ: INS minus truth, R_ins = exp(−φ) R_true, bias estimate = true − residual.
  ErrorCorrection d;
  d.delta_p_nav = Eigen::Vector3d(0.3, -0.2, 0.1);
  d.delta_v_nav = Eigen::Vector3d(-0.05, 0.02, 0.01);
  d.phi_nav = Eigen::Vector3d(0.01, -0.02, 0.03);
  d.accel_bias_body = Eigen::Vector3d(0.01, 0.02, -0.03);
  d.gyro_bias_body = Eigen::Vector3d(1e-3, -2e-3, 5e-4);
  InsState wrong = truth;
  wrong.p_nav += d.delta_p_nav;
  wrong.v_nav += d.delta_v_nav;
  wrong.R_nav_body = SO3::exp(-d.phi_nav) * truth.R_nav_body;
  wrong.accel_bias = truth.accel_bias - d.accel_bias_body;
  wrong.gyro_bias = truth.gyro_bias - d.gyro_bias_body;

  const auto dx = error_state_between(wrong, truth);
  EXPECT_LT((dx.segment<3>(err15::kPos) - d.delta_p_nav).norm(), 1e-12);
  EXPECT_LT((dx.segment<3>(err15::kAtt) - d.phi_nav).norm(), 1e-12);
  EXPECT_LT((dx.segment<3>(err15::kAccBias) - d.accel_bias_body).norm(), 1e-12);

  Strapdown ins(StrapdownConfig{}, wrong);
  ins.apply_correction(correction_from_error_state(ErrorModelKind::k15, dx, wrong));
  EXPECT_LT(error_state_between(ins.state(), truth).norm(), 1e-12);
  EXPECT_EQ(ins.stats().corrections, 1u);
}

TEST(Strapdown, HoldVerticalKeepsHeightAndVerticalVelocity) {
  const auto motion = test::smooth_motion();
  StrapdownConfig config;
  config.hold_vertical = true;
  const Strapdown ins = run(motion, 0.0, 5.0, config);
  EXPECT_EQ(ins.state().v_nav.z(), 0.0);
  EXPECT_EQ(ins.state().p_nav.z(), motion.state(0.0).p_nav.z());
}

}  // namespace
}  // namespace fednav::ins
