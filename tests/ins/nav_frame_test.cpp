#include <fednav/core/euler.hpp>
#include <fednav/ins/nav_frame.hpp>
#include <fednav/ins/orientation_error.hpp>
#include <fednav/ins/orientation_filter.hpp>
#include <fednav/ins/strapdown.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fednav::ins {
namespace {

TEST(NavFrame, NormalGravityAtEquatorPoleAndHeight) {
  NavFrameConfig f;
  f.gravity_model = GravityModel::kNormal;
  EXPECT_NEAR(gravity_magnitude(f), 9.7803253359, 1e-9);
  f.latitude_rad = std::numbers::pi / 2.0;
  EXPECT_NEAR(gravity_magnitude(f), 9.8321849378, 1e-6);
  f.height_m = 1000.0;
  EXPECT_NEAR(gravity_magnitude(f), 9.8321849378 - 3.086e-3, 1e-6);
  EXPECT_EQ(gravity_nav(NavFrameConfig{}), Eigen::Vector3d(0, 0, -9.80665));
  EXPECT_TRUE(earth_rate_nav(NavFrameConfig{}).isZero());
}

TEST(NavFrame, InsAtRestOnTheRotatingEarthStaysAtRest) {
  // A body at rest in the ENU frame measures the Earth rate and −g; the INS must not move or turn
  // (a sign error in the Earth-rate terms turns it by 2 Ω t ≈ 0.017 rad in 2 min; leaving out the
  // frame's turn during a step moves it by 8 mm).
  StrapdownConfig config;
  config.frame.earth_rotation = true;
  config.frame.latitude_rad = 0.9;
  InsState start;
  start.R_nav_body = from_euler_zyx({0.4, 0.05, -0.1});
  Strapdown ins(config, start);
  ImuSample s;
  s.angular_velocity = start.R_nav_body.inverse() * earth_rate_nav(config.frame);
  s.specific_force = start.R_nav_body.inverse() * -gravity_nav(config.frame);
  for (int k = 0; k <= 24000; ++k) {  // 120 s
    s.time = k * 0.005;
    ins.propagate(s);
  }
  EXPECT_LT((ins.state().R_nav_body * start.R_nav_body.inverse()).angle(), 1e-9);
  EXPECT_LT(ins.state().p_nav.norm(), 1e-5);
}

TEST(OrientationFilter, ConvergesFromAWrongInitialAttitudeAndMatchesGyroIntegrationWithoutGains) {
  const SO3 truth = from_euler_zyx({1.0, 0.1, -0.2});
  const Eigen::Vector3d field_nav(0.0, 20.0, -40.0);
  ImuSample imu;
  imu.specific_force = truth.inverse() * Eigen::Vector3d(0, 0, 9.80665);
  MagnetometerSample mag;
  mag.field = truth.inverse() * field_nav;
  const SO3 wrong = from_euler_zyx({1.3, 0.0, 0.0});
  OrientationFilterConfig config;
  config.accel_gain = 1.0;
  config.mag_gain = 1.0;
  OrientationFilter filter(config, wrong);
  for (int k = 0; k <= 4000; ++k) {  // 20 s at 200 Hz
    imu.time = mag.time = k * 0.005;
    EXPECT_TRUE(filter.update(imu, &mag));
  }
  const OrientationError e = orientation_error(filter.R_nav_body(), truth);
  EXPECT_LT(e.total, 1e-3);
  EXPECT_GT(orientation_error(wrong, truth).total, 0.2);
  // Without gains it is dead reckoning: a constant rate for 1 s turns it by that rate.
  OrientationFilterConfig none;
  none.accel_gain = 0.0;
  none.mag_gain = 0.0;
  OrientationFilter dr(none, SO3(), Eigen::Vector3d(0, 0, 0.01));
  ImuSample turn;
  turn.angular_velocity = Eigen::Vector3d(0, 0, 0.51);
  for (int k = 0; k <= 200; ++k) {
    turn.time = k * 0.005;
    dr.update(turn);
  }
  EXPECT_NEAR(to_euler_zyx(dr.R_nav_body()).yaw, 0.5, 1e-12);
  turn.time = 0.5;  // back in time: ignored
  EXPECT_FALSE(dr.update(turn));
}

TEST(OrientationError, SplitsHeadingAndInclination) {
  const SO3 truth = from_euler_zyx({0.3, 0.2, -0.1});
  const OrientationError h = orientation_error(SO3::rot_z(0.05) * truth, truth);
  EXPECT_NEAR(h.heading, 0.05, 1e-12);
  EXPECT_NEAR(h.inclination, 0.0, 1e-7);
  const OrientationError i = orientation_error(SO3::rot_x(0.04) * truth, truth);
  EXPECT_NEAR(i.inclination, 0.04, 1e-12);
  EXPECT_NEAR(i.heading, 0.0, 1e-12);
  EXPECT_NEAR(rms({h, i}).total, std::sqrt((0.05 * 0.05 + 0.04 * 0.04) / 2.0), 1e-12);
}

}  // namespace
}  // namespace fednav::ins
