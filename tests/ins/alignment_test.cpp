#include <fednav/core/error.hpp>
#include <fednav/core/euler.hpp>
#include <fednav/ins/alignment.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace fednav::ins {
namespace {

constexpr double kG = 9.80665;
constexpr double kT = 0.005;
const Eigen::Vector3d kFieldNav(0.0, 20.0, -40.0);  // µT, ENU, magnetic north = true north

Eigen::Vector3d gaussian3(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return {n(rng), n(rng), n(rng)};
}

// Still IMU data at attitude R with sensor biases and white noise.
std::vector<ImuSample> still_imu(const SO3& R, double seconds, const Eigen::Vector3d& accel_bias,
                                 const Eigen::Vector3d& gyro_bias, double accel_sigma, double gyro_sigma,
                                 std::mt19937& rng, double t0 = 0.0) {
  std::vector<ImuSample> out;
  for (int k = 0; k * kT <= seconds; ++k) {
    ImuSample s;
    s.time = t0 + k * kT;
    s.specific_force = R.inverse() * Eigen::Vector3d(0, 0, kG) + accel_bias + gaussian3(rng, accel_sigma);
    s.angular_velocity = gyro_bias + gaussian3(rng, gyro_sigma);
    out.push_back(s);
  }
  return out;
}

TEST(Alignment, LevellingErrorIsBoundedByAccelerometerBiasOverG) {
  std::mt19937 rng(7);
  const EulerZYX truth{0.7, -0.05, 0.1};
  const Eigen::Vector3d bias(0.0, 0.05, 0.0);  // m/s², on body y: tilts the roll estimate
  const auto imu = still_imu(from_euler_zyx(truth), 5.0, bias, Eigen::Vector3d(1e-3, -2e-3, 5e-4), 0.02, 1e-3, rng);
  const LevellingResult r = level(imu, {0.0, 5.0});
  EXPECT_EQ(r.samples, imu.size());
  const double bound = bias.norm() / kG + 4.0 * 0.02 / std::sqrt(static_cast<double>(r.samples)) / kG;
  EXPECT_LT(std::abs(r.roll - truth.roll), bound);
  EXPECT_GT(std::abs(r.roll - truth.roll), 0.5 * bias.norm() / kG);  // the error is the bias's, as predicted
  EXPECT_LT(std::abs(r.pitch - truth.pitch), 4.0 * 0.02 / std::sqrt(static_cast<double>(r.samples)) / kG + 1e-4);
  EXPECT_LT((r.mean_angular_velocity - Eigen::Vector3d(1e-3, -2e-3, 5e-4)).norm(), 1e-4);
  EXPECT_THROW((void)level(imu, {10.0, 11.0}), Error);
}

TEST(Alignment, StillDetectorFindsTheStillStretches) {
  std::mt19937 rng(3);
  std::vector<ImuSample> imu = still_imu(SO3(), 3.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.01, 1e-3, rng);
  for (int k = 1; k * kT <= 3.0; ++k) {  // 3 s of rocking
    ImuSample s;
    s.time = 3.0 + k * kT;
    s.angular_velocity = Eigen::Vector3d(std::sin(4.0 * s.time), 0.0, 0.5);
    s.specific_force = Eigen::Vector3d(0.5 * std::cos(3.0 * s.time), 0.0, kG);
    imu.push_back(s);
  }
  const auto tail = still_imu(SO3(), 3.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.01, 1e-3, rng, 6.0 + kT);
  imu.insert(imu.end(), tail.begin(), tail.end());
  const auto still = detect_still_intervals(imu);
  ASSERT_EQ(still.size(), 2u);
  EXPECT_NEAR(still[0].begin, 0.0, 1e-12);
  EXPECT_NEAR(still[0].end, 3.0, 0.2);
  EXPECT_NEAR(still[1].begin, 6.0, 0.2);
  EXPECT_NEAR(still[1].end, 9.0, 0.01);
}

// A ground robot pulling away gently: 0.25 m/s² forward, no rotation, no vibration. The variance
// tests see nothing; the still interval must still end where the motion starts, not run on
// through the steady acceleration (and the constant-velocity cruise after it).
TEST(Alignment, StillDetectorEndsAtASteadyGentleAcceleration) {
  std::mt19937 rng(5);
  std::vector<ImuSample> imu =
      still_imu(SO3(), 5.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.005, 1e-3, rng);
  for (int k = 1; k * kT <= 10.0; ++k) {
    ImuSample s;
    s.time = 5.0 + k * kT;
    const double a = k * kT <= 1.6 ? 0.25 : 0.0;  // then cruise at 0.4 m/s
    s.specific_force = Eigen::Vector3d(a, 0.0, kG) + gaussian3(rng, 0.005);
    s.angular_velocity = gaussian3(rng, 1e-3);
    imu.push_back(s);
  }
  const auto still = detect_still_intervals(imu);
  ASSERT_FALSE(still.empty());
  EXPECT_NEAR(still[0].begin, 0.0, 1e-12);
  EXPECT_GT(still[0].end, 4.5);
  EXPECT_LT(still[0].end, 5.3);  // the robot has moved 1 cm by 5.3 s
}

TEST(Alignment, HeadingFromTiltedMagnetometer) {
  for (double yaw : {-2.5, -0.3, 0.0, 1.2, 3.0}) {
    for (double roll : {-0.3, 0.0, 0.2}) {
      const double pitch = 0.15;
      const SO3 R = from_euler_zyx({yaw, pitch, roll});
      EXPECT_NEAR(wrap_angle(heading_from_magnetometer(R.inverse() * kFieldNav, roll, pitch) - yaw), 0.0, 1e-9);
      // With declination D the field points D east of true north.
      const double D = 0.2;
      const Eigen::Vector3d field_declined = SO3::rot_z(-D) * kFieldNav;
      EXPECT_NEAR(wrap_angle(heading_from_magnetometer(R.inverse() * field_declined, roll, pitch, D) - yaw), 0.0, 1e-9);
    }
  }
}

TEST(Alignment, PlanarHardSoftIronFitRecoversAKnownDistortion) {
  std::mt19937 rng(11);
  Eigen::Matrix3d W;
  W << 1.2, 0.1, 0.0, 0.1, 0.9, 0.0, 0.0, 0.0, 1.0;
  const Eigen::Vector3d hard(15.0, -8.0, 3.0);
  std::vector<MagnetometerSample> mag;
  std::vector<double> yaws;
  for (int k = 0; k < 400; ++k) {
    const double yaw = 2.0 * std::numbers::pi * k / 400.0 - std::numbers::pi;
    MagnetometerSample m;
    m.time = k * 0.05;
    m.field = W * (SO3::rot_z(yaw).inverse() * kFieldNav) + hard + gaussian3(rng, 0.2);
    mag.push_back(m);
    yaws.push_back(yaw);
  }
  const MagCalibration cal = fit_mag_calibration_planar(mag);
  EXPECT_NEAR(cal.hard_iron.x(), hard.x(), 0.1);
  EXPECT_NEAR(cal.hard_iron.y(), hard.y(), 0.1);
  double worst_raw = 0.0;
  double worst_cal = 0.0;
  for (std::size_t i = 0; i < mag.size(); ++i) {
    worst_raw = std::max(worst_raw, std::abs(wrap_angle(heading_from_magnetometer(mag[i].field, 0, 0) - yaws[i])));
    worst_cal =
        std::max(worst_cal, std::abs(wrap_angle(heading_from_magnetometer(cal.apply(mag[i].field), 0, 0) - yaws[i])));
  }
  EXPECT_GT(worst_raw, 0.3);                             // uncalibrated: tens of degrees off
  EXPECT_LT(worst_cal, 2.0 * std::numbers::pi / 180.0);  // calibrated: within the noise
  std::vector<MagnetometerSample> constant(20, MagnetometerSample{0.0, Eigen::Vector3d(1, 2, 3)});
  EXPECT_THROW((void)fit_mag_calibration_planar(constant), Error);
}

TEST(Alignment, AlignStaticSetsAttitudeHeadingAndGyroBias) {
  std::mt19937 rng(5);
  const EulerZYX truth{-1.1, 0.04, -0.06};
  const SO3 R = from_euler_zyx(truth);
  const Eigen::Vector3d gyro_bias(2e-3, -1e-3, 3e-3);
  const auto imu = still_imu(R, 4.0, Eigen::Vector3d::Zero(), gyro_bias, 0.02, 1e-3, rng);
  std::vector<MagnetometerSample> mag;
  for (const auto& s : imu) mag.push_back({s.time, R.inverse() * kFieldNav + gaussian3(rng, 0.3)});
  AlignmentConfig config;
  config.initial_yaw.reset();
  const AlignmentResult r = align_static(imu, mag, config);
  EXPECT_TRUE(r.heading_from_magnetometer);
  EXPECT_LT((r.state.R_nav_body * R.inverse()).angle(), 0.01);
  EXPECT_LT((r.state.gyro_bias - gyro_bias).norm(), 1e-4);
  EXPECT_NEAR(r.state.time, r.window.end, 1e-12);
  config.initial_yaw = 0.5;
  EXPECT_NEAR(align_static(imu, mag, config).yaw, 0.5, 1e-15);
  config.initial_yaw.reset();
  EXPECT_THROW((void)align_static(imu, {}, config), Error);
}

}  // namespace
}  // namespace fednav::ins
