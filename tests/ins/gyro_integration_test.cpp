#include <fednav/ins/gyro_integration.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

namespace fednav::ins {
namespace {

std::vector<ImuSample> samples(double rate, double seconds, const std::function<Eigen::Vector3d(double)>& omega) {
  std::vector<ImuSample> out;
  const int n = static_cast<int>(std::lround(seconds * rate));
  for (int k = 0; k <= n; ++k) {
    ImuSample s;
    s.time = k / rate;
    s.angular_velocity = omega(s.time);
    out.push_back(s);
  }
  return out;
}

double angle_between(const SO3& a, const SO3& b) { return (a.inverse() * b).angle(); }

TEST(GyroIntegration, ConstantRateGivesTheExactRotationBetweenSampleTimes) {
  const Eigen::Vector3d w(0.3, -0.2, 0.9);
  const auto imu = samples(200.0, 2.0, [&](double) { return w; });
  // t0 and t1 fall between samples: the cut intervals must be counted exactly
  const double t0 = 0.4123, t1 = 0.4456;
  const std::optional<SO3> R = integrate_gyro(imu, t0, t1);
  ASSERT_TRUE(R.has_value());
  EXPECT_LT(angle_between(*R, SO3::exp(w * (t1 - t0))), 1e-12);
}

TEST(GyroIntegration, BiasIsRemovedFromEveryReading) {
  const Eigen::Vector3d w(0.0, 0.1, 0.5), bias(0.01, -0.02, 0.03);
  const auto imu = samples(100.0, 1.0, [&](double) { return w + bias; });
  const std::optional<SO3> R = integrate_gyro(imu, 0.1, 0.9, bias);
  ASSERT_TRUE(R.has_value());
  EXPECT_LT(angle_between(*R, SO3::exp(w * 0.8)), 1e-12);
}

TEST(GyroIntegration, VaryingYawRateMatchesTheIntegralToFirstOrder) {
  // ω_z(t) = 2 t: yaw(t0 → t1) = t1² − t0²; zero-order hold errs by ≈ ω̇ dt (t1 − t0) / 2
  const auto imu = samples(200.0, 1.0, [](double t) { return Eigen::Vector3d(0.0, 0.0, 2.0 * t); });
  const double t0 = 0.2, t1 = 0.7;
  const std::optional<SO3> R = integrate_gyro(imu, t0, t1);
  ASSERT_TRUE(R.has_value());
  const double yaw = R->log().z();
  EXPECT_NEAR(yaw, t1 * t1 - t0 * t0, 1.01 * 2.0 * 0.005 * (t1 - t0) / 2.0);
  EXPECT_GT(std::abs(yaw - (t1 * t1 - t0 * t0)), 1e-6);  // it is a hold, not the exact integral
}

TEST(GyroIntegration, EqualTimesGiveIdentity) {
  const auto imu = samples(200.0, 1.0, [](double) { return Eigen::Vector3d(1.0, 2.0, 3.0); });
  const std::optional<SO3> R = integrate_gyro(imu, 0.5, 0.5);
  ASSERT_TRUE(R.has_value());
  EXPECT_LT(R->angle(), 1e-15);
}

TEST(GyroIntegration, RefusesUncoveredIntervalsGapsAndReversedTimes) {
  auto imu = samples(200.0, 1.0, [](double) { return Eigen::Vector3d(0.0, 0.0, 1.0); });
  EXPECT_FALSE(integrate_gyro(imu, -0.1, 0.5).has_value());
  EXPECT_FALSE(integrate_gyro(imu, 0.5, 1.2).has_value());
  EXPECT_FALSE(integrate_gyro(imu, 0.6, 0.5).has_value());
  EXPECT_FALSE(integrate_gyro({}, 0.0, 0.1).has_value());
  imu.erase(imu.begin() + 100, imu.begin() + 140);  // a 0.2 s gap at 0.5 s
  EXPECT_FALSE(integrate_gyro(imu, 0.4, 0.8).has_value());
  EXPECT_TRUE(integrate_gyro(imu, 0.8, 0.9).has_value());
}

}  // namespace
}  // namespace fednav::ins
