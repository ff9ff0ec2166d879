// Sub-filters 3 (INS/wheel odometry) and 4 (INS/GNSS) on synthetic truth (synthetic_scenario.hpp):
// odometry against free inertial on a straight-ish and a curved path, the odometer's scale
// factor converging to an injected one, GNSS fixes bounding the drift, a GNSS fault excluded and
// re-admitted, and bad input refused.
#include "fusion/synthetic_scenario.hpp"
#include "support/random.hpp"

#include <fednav/core/error.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>

namespace fednav::fusion {
namespace {

using synthetic::Config;
using synthetic::Path;

// What the aiding sensors give, from the truth of a scenario.
struct AidingConfig {
  bool odometry = true;
  double odometry_scale = 1.0;  // v_odo = scale · v_true
  double odometry_noise = 0.0;  // m/s per axis
  int odometry_every = 20;      // IMU samples per fix (10 Hz)
  bool gnss = false;
  double gnss_noise = 0.5;       // m per axis
  int gnss_every = 200;          // 1 Hz
  synthetic::Window gnss_fault;  // fixes offset by gnss_fault_offset inside
  Eigen::Vector3d gnss_fault_offset = Eigen::Vector3d(15.0, 0.0, 0.0);
  unsigned seed = 7;
};

struct Outcome {
  double final_error = 0.0;           // m, horizontal
  double max_error = 0.0;             // m, horizontal
  double odometry_scale_error = 0.0;  // the navigator's δs at the end
  std::vector<FixReport> odometry, gnss;
};

NavigatorConfig filter_config(const Config& c, const AidingConfig& a) {
  NavigatorConfig nc = synthetic::matching_config(c, MainFilterMode::kHybrid);
  nc.error_model = ins::ErrorModelKind::k15;
  nc.strapdown.hold_vertical = false;
  nc.use_lidar = nc.use_visual = false;
  nc.use_odometry = a.odometry;
  nc.use_gnss = a.gnss;
  nc.odometry.velocity_noise = std::max(a.odometry_noise, 0.01);
  nc.gnss.position_noise = a.gnss_noise;
  nc.gnss.bias_sigma = 0.1;
  nc.record_history = false;
  return nc;
}

Outcome run_aided(const synthetic::Scenario& sc, const NavigatorConfig& nc, const AidingConfig& a) {
  FederatedNavigator nav(nc, sc.initial);
  std::mt19937_64 rng(a.seed);
  std::normal_distribution<double> N(0.0, 1.0);
  const auto randn3 = [&] { return test::draw3(N, rng); };
  Outcome out;
  for (std::size_t k = 0; k < sc.imu.size(); ++k) {
    nav.add_imu(sc.imu[k]);
    const NavState& truth = sc.truth[k];
    const SO3 R = truth.T_world_body.rotation();
    if (a.odometry && k > 0 && k % a.odometry_every == 0) {
      OdometryFix fix;
      fix.time = truth.time;
      fix.velocity = a.odometry_scale * (R.inverse() * truth.v_world) + a.odometry_noise * randn3();
      out.odometry.push_back(nav.add_odometry(fix));
    }
    if (a.gnss && k > 0 && k % a.gnss_every == 0) {
      GnssPositionFix fix;
      fix.time = truth.time;
      fix.p_nav = truth.T_world_body.translation() + a.gnss_noise * randn3();
      if (a.gnss_fault.contains(truth.time)) fix.p_nav += a.gnss_fault_offset;
      fix.from_origin = fix.p_nav - sc.truth.front().T_world_body.translation();
      out.gnss.push_back(nav.add_gnss(fix));
    }
    const double e = (nav.state().T_world_body.translation() - truth.T_world_body.translation()).head<2>().norm();
    out.max_error = std::max(out.max_error, e);
    out.final_error = e;
  }
  out.odometry_scale_error = nav.odometry_scale_error();
  return out;
}

double free_inertial_error(const synthetic::Scenario& sc, const Config& c) {
  AidingConfig none;
  none.odometry = false;
  return run_aided(sc, filter_config(c, none), none).final_error;
}

class OdometryPaths : public ::testing::TestWithParam<Path> {};

TEST_P(OdometryPaths, PerfectOdometryFollowsTheTruthFarBetterThanFreeInertial) {
  Config c;
  c.path = GetParam();
  c.duration = 120.0;
  const synthetic::Scenario sc = synthetic::make_scenario(c);
  AidingConfig a;
  const Outcome aided = run_aided(sc, filter_config(c, a), a);
  const double free = free_inertial_error(sc, c);
  EXPECT_GT(free, 5.0) << "free inertial should drift over 120 s";
  EXPECT_LT(aided.final_error, 0.05 * free) << "free inertial " << free << " m";
  // the heading is not observable from a velocity: the gyro bias turns the path slowly
  EXPECT_LT(aided.max_error, 0.1 * free) << "free inertial " << free << " m";
  for (const FixReport& r : aided.odometry) ASSERT_EQ(r.outcome, FixOutcome::kUpdated);
}

INSTANTIATE_TEST_SUITE_P(StraightAndCurved, OdometryPaths, ::testing::Values(Path::kZigzag, Path::kCircle));

TEST(Odometry, ScaleFactorConvergesToTheInjectedOneWithGnss) {
  Config c;
  c.duration = 180.0;
  const synthetic::Scenario sc = synthetic::make_scenario(c);
  AidingConfig a;
  a.odometry_scale = 1.05;
  a.odometry_noise = 0.02;
  a.gnss = true;
  for (MainFilterMode mode : {MainFilterMode::kHybrid, MainFilterMode::kCentralized, MainFilterMode::kClassic}) {
    NavigatorConfig nc = filter_config(c, a);
    nc.mode = mode;
    nc.odometry.scale_sigma = 0.1;
    const Outcome out = run_aided(sc, nc, a);
    // the hybrid's fusion reset inflates the local states' part explained by the common ones
    // with P_g/β (split_local_states): δs converges slower (0.032 after 180 s on this seed)
    EXPECT_NEAR(out.odometry_scale_error, 0.05, mode == MainFilterMode::kHybrid ? 0.02 : 0.01) << to_string(mode);
    EXPECT_LT(out.final_error, 1.0) << to_string(mode);
  }
}

TEST(Odometry, ScaleIsHeldWithoutAnAbsoluteSensor) {
  Config c;
  c.duration = 60.0;
  const synthetic::Scenario sc = synthetic::make_scenario(c);
  AidingConfig a;
  a.odometry_scale = 1.05;
  const Outcome out = run_aided(sc, filter_config(c, a), a);
  EXPECT_LT(std::abs(out.odometry_scale_error), 1e-4);  // OdometerCalibration::kWithAbsoluteAiding
}

TEST(Gnss, FixesBoundTheInertialDrift) {
  Config c;
  c.duration = 150.0;
  const synthetic::Scenario sc = synthetic::make_scenario(c);
  AidingConfig a;
  a.odometry = false;
  a.gnss = true;
  const Outcome out = run_aided(sc, filter_config(c, a), a);
  const double free = free_inertial_error(sc, c);
  EXPECT_GT(free, 10.0);
  EXPECT_LT(out.final_error, 1.5);
  // bounded after the first fixes, not merely small at the end
  EXPECT_LT(out.max_error, 2.5);
}

TEST(Gnss, AFaultyReceiverIsExcludedAndReadmitted) {
  Config c;
  c.duration = 150.0;
  const synthetic::Scenario sc = synthetic::make_scenario(c);
  AidingConfig a;
  a.odometry_noise = 0.02;
  a.gnss = true;
  a.gnss_fault = synthetic::Window{60.0, 20.0};
  NavigatorConfig nc = filter_config(c, a);
  nc.odometry.calibration = OdometerCalibration::kFixed;
  const Outcome out = run_aided(sc, nc, a);
  int monitored_in_fault = 0, updated_after = 0;
  for (std::size_t i = 0; i < out.gnss.size(); ++i) {
    const double t = static_cast<double>(i + 1);  // 1 Hz fixes from t = 1 s
    if (a.gnss_fault.contains(t) &&
        (out.gnss[i].outcome == FixOutcome::kMonitored || out.gnss[i].outcome == FixOutcome::kGated))
      ++monitored_in_fault;
    if (t > 100.0 && out.gnss[i].outcome == FixOutcome::kUpdated) ++updated_after;
  }
  EXPECT_GE(monitored_in_fault, 15) << "the 15 m offset should be kept out of the fusion";
  EXPECT_GE(updated_after, 40) << "the receiver should be re-admitted after the fault";
  EXPECT_EQ(out.gnss.back().health, Health::kHealthy);
  EXPECT_LT(out.max_error, 2.0) << "the fault must not reach the fused solution";
}

TEST(OdometryGnss, BadInputIsRefused) {
  Config c;
  c.duration = 2.0;
  const synthetic::Scenario sc = synthetic::make_scenario(c);
  AidingConfig a;
  a.gnss = true;
  FederatedNavigator nav(filter_config(c, a), sc.initial);
  OdometryFix early;
  early.time = 0.5;
  EXPECT_EQ(nav.add_odometry(early).outcome, FixOutcome::kRefusedNoImu);
  for (std::size_t k = 0; k < 201; ++k) nav.add_imu(sc.imu[k]);  // to t = 1 s
  OdometryFix nan_fix;
  nan_fix.time = 1.0;
  nan_fix.velocity.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(nav.add_odometry(nan_fix).outcome, FixOutcome::kRefusedNonFinite);
  OdometryFix good;
  good.time = 1.0;
  good.velocity = sc.truth[200].T_world_body.rotation().inverse() * sc.truth[200].v_world;
  EXPECT_EQ(nav.add_odometry(good).outcome, FixOutcome::kUpdated);
  OdometryFix back = good;
  back.time = 0.99;  // stamps going back
  EXPECT_EQ(nav.add_odometry(back).outcome, FixOutcome::kRefusedTime);
  EXPECT_EQ(nav.add_odometry(good).outcome, FixOutcome::kRefusedTime);  // a repeated stamp
  GnssPositionFix gnss;
  gnss.time = 1.0;
  gnss.p_nav.y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(nav.add_gnss(gnss).outcome, FixOutcome::kRefusedNonFinite);
  AttitudeFix attitude;
  attitude.time = 1.0;
  attitude.covariance(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(nav.add_attitude(attitude).outcome, FixOutcome::kRefusedNonFinite);
  EXPECT_EQ(nav.stats().refused[index(SubFilterKind::kOdometry)], 4u);
  EXPECT_TRUE(nav.state().T_world_body.translation().allFinite());
}

TEST(OdometryGnss, SwitchedOffSubFiltersIgnoreTheirFixes) {
  Config c;
  c.duration = 2.0;
  const synthetic::Scenario sc = synthetic::make_scenario(c);
  AidingConfig a;
  a.odometry = false;
  FederatedNavigator nav(filter_config(c, a), sc.initial);
  for (std::size_t k = 0; k < 201; ++k) nav.add_imu(sc.imu[k]);
  OdometryFix fix;
  fix.time = 1.0;
  EXPECT_EQ(nav.add_odometry(fix).outcome, FixOutcome::kIgnored);
  GnssPositionFix gnss;
  gnss.time = 1.0;
  EXPECT_EQ(nav.add_gnss(gnss).outcome, FixOutcome::kIgnored);
}

TEST(OdometryGnss, RejectsInconsistentConfig) {
  Config c;
  c.duration = 1.0;
  const synthetic::Scenario sc = synthetic::make_scenario(c);
  NavigatorConfig nc = filter_config(c, AidingConfig{});
  nc.gnss.axes = GnssAxes::kAll;
  nc.error_model = ins::ErrorModelKind::k12;
  nc.strapdown.hold_vertical = true;
  EXPECT_THROW(FederatedNavigator(nc, sc.initial), Error);
  nc = filter_config(c, AidingConfig{});
  nc.odometry.scale_sigma = 0.0;
  EXPECT_THROW(FederatedNavigator(nc, sc.initial), Error);
}

}  // namespace
}  // namespace fednav::fusion
