// Wheel odometry and GNSS in the streaming navigator and `fednav run`: the GNSS frame, bad input
// refused with the sensor named, the moving start, and the real Husky bag of robot_localization's
// regression test (../shared/data/fusion/husky_imu_wheelodom_gps_rl_test1).
#include "support/test_data.hpp"

#include "pipeline/gnss_frame.hpp"

#include <fednav/core/error.hpp>
#include <fednav/core/euler.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/io/dataset_writer.hpp>
#include <fednav/pipeline/initial_state.hpp>
#include <fednav/pipeline/navigator.hpp>
#include <fednav/pipeline/run.hpp>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <string>

namespace fednav::pipeline {
namespace {

const char* const kHuskyBag = "fusion/husky_imu_wheelodom_gps_rl_test1/test1.bag";

std::string husky_sensors() {
  return (std::filesystem::path(FEDNAV_SOURCE_DIR) / "configs" / "husky_rl_test1.sensors.yaml").string();
}

TEST(GnssFrame, EnuOfTheWgs84Ellipsoid) {
  const LocalTangentPlane plane(42.0, -71.0, 10.0);
  const Eigen::Vector3d north = plane.enu(42.001, -71.0, 10.0);
  EXPECT_NEAR(north.y(), 111.07, 0.02);  // 0.001° of latitude at 42°: the meridian radius M · 1.745e-5
  EXPECT_NEAR(north.x(), 0.0, 1e-6);
  const Eigen::Vector3d east = plane.enu(42.0, -70.999, 10.0);
  EXPECT_NEAR(east.x(), 82.85, 0.02);  // the prime-vertical radius N cos φ · 1.745e-5
  EXPECT_NEAR(plane.enu(42.0, -71.0, 15.0).z(), 5.0, 1e-6);
}

TEST(GnssFrame, TiesTheYawFromTheFirstMotionAndTurnsLaterFixes) {
  const LocalTangentPlane plane(42.0, -71.0, 0.0);
  const double yaw = 0.6;  // rad, ENU → nav
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  GnssFrame frame(20.0);
  const Eigen::Vector3d ins_origin(5.0, -3.0, 0.0);
  std::optional<fusion::GnssPositionFix> tied;
  for (int k = 0; k <= 30 && !tied; ++k) {
    io::GnssFix fix;
    fix.time = k;
    fix.latitude_deg = 42.0 + k * 1e-5;  // north at 1.1 m/s
    fix.longitude_deg = -71.0;
    const Eigen::Vector3d enu = plane.enu(fix.latitude_deg, fix.longitude_deg, 0.0);
    tied = frame.convert(fix, ins_origin + R * enu);
    if (k < 18) {
      EXPECT_FALSE(tied) << "held until both have moved 20 m";
    }
  }
  ASSERT_TRUE(tied);
  ASSERT_TRUE(frame.yaw());
  EXPECT_NEAR(*frame.yaw(), yaw, 1e-6);
  const Eigen::Vector3d enu = plane.enu(tied->time * 1e-5 + 42.0, -71.0, 0.0);
  EXPECT_LT((tied->p_nav - (ins_origin + R * enu)).norm(), 1e-6);
}

NavigatorConfig odometry_config() {
  NavigatorConfig c;
  c.use_lidar = c.use_camera = false;
  return c;
}

TEST(Navigator, OdometryAndGnssBadInputIsRefusedNamingTheSensor) {
  NavigatorStart start;
  Navigator nav(odometry_config(), SensorRig{}, start);
  io::OdometrySample odo;
  odo.time = 1.0;
  odo.linear_velocity.x() = std::numeric_limits<double>::quiet_NaN();
  const AddResult nan = nav.add(odo);
  EXPECT_EQ(nan.outcome, AddOutcome::kBadData);
  EXPECT_NE(nan.message.find("odometry"), std::string::npos) << nan.message;
  odo.linear_velocity.x() = 0.5;
  ImuSample imu;
  for (int k = 0; k <= 100; ++k) {
    imu.time = 0.01 * k;
    imu.specific_force = Eigen::Vector3d(0.0, 0.0, 9.80665);
    ASSERT_TRUE(nav.add(imu).accepted());
  }
  odo.time = 0.2;  // older than the data already processed (max_latency 0.1 s)
  const AddResult late = nav.add(odo);
  EXPECT_EQ(late.outcome, AddOutcome::kTooLate);
  EXPECT_EQ(late.message.rfind("odometry:", 0), 0u) << late.message;
  io::GnssFix fix;
  fix.time = 0.95;
  fix.latitude_deg = std::numeric_limits<double>::infinity();
  const AddResult gnss = nav.add(fix);
  EXPECT_EQ(gnss.outcome, AddOutcome::kBadData);
  EXPECT_NE(gnss.message.find("gnss"), std::string::npos) << gnss.message;
  EXPECT_EQ(nav.health(Sensor::kOdometry).refused, 2u);
  EXPECT_EQ(nav.health(Sensor::kGnss).refused, 1u);
}

// Rule 2 of initial_state.hpp: an IMU turning in place the whole time (no still window, no
// orientation in the data) is levelled on its mean specific force, gyro bias 0; its yaw and
// position are the ground truth's, as for a static start.
TEST(MovingStart, WithoutOrientationRollAndPitchFromTheMeanSpecificForce) {
  const std::string dir = test::scratch_dir("moving_start_levelling");
  io::SensorsInfo sensors;
  sensors.imu = io::ImuInfo{};
  sensors.imu->rate_hz = 100.0;
  io::DatasetWriter writer(dir, sensors);
  const double pitch = 0.1, roll = -0.05;
  const SO3 R_tilt = from_euler_zyx(EulerZYX{0.0, pitch, roll});
  for (int k = 0; k <= 500; ++k) {
    const double t = 0.01 * k;
    ImuSample s;
    s.time = t;
    // yaw rate 0.3 sin(2t) about the vertical: the gyro's spread keeps the detector from a still window
    s.angular_velocity = R_tilt.inverse() * Eigen::Vector3d(0.0, 0.0, 0.3 * std::sin(2.0 * t));
    s.specific_force = R_tilt.inverse() * Eigen::Vector3d(0.0, 0.0, 9.80665);  // turning about z leaves f alone
    writer.add_imu(s);
    NavState truth;
    truth.time = t;
    truth.T_world_body = SE3(SO3::rot_z(0.7) * R_tilt, Eigen::Vector3d(1.0, 2.0, 0.0));
    writer.add_groundtruth(truth);
  }
  writer.finish();
  const io::Dataset data = io::Dataset::open(dir);
  StartOptions refuse;
  refuse.moving_start = MovingStart::kRefuse;
  EXPECT_THROW((void)initial_state(data, refuse), Error) << "the data has no still window";
  const InitialState start = initial_state(data);
  EXPECT_EQ(start.kind, StartKind::kMovingLevelling);
  const EulerZYX e = to_euler_zyx(start.state.R_nav_body);
  EXPECT_NEAR(e.pitch, pitch, 1e-6);
  EXPECT_NEAR(e.roll, roll, 1e-6);
  EXPECT_NEAR(e.yaw, 0.7, 1e-9) << "the ground truth's yaw at the start";
  EXPECT_EQ(start.position_source, "groundtruth");
  EXPECT_LT((start.state.p_nav - Eigen::Vector3d(1.0, 2.0, 0.0)).norm(), 1e-9);
  EXPECT_EQ(start.state.gyro_bias, Eigen::Vector3d::Zero());
  EXPECT_EQ(start.state.time, 0.0);
  const fusion::InitialUncertainty u = moving_start_uncertainty(start, false, fusion::InitialUncertainty{});
  EXPECT_EQ(u.velocity, 0.5);
  EXPECT_EQ(u.gyro_bias, 0.01);
}

TEST(HuskyBag, NoStillWindowStartsFromTheImuOrientation) {
  FEDNAV_REQUIRE_SHARED_DATA(kHuskyBag);
  io::DatasetOptions options;
  options.sensors_file = husky_sensors();
  const io::Dataset data = io::Dataset::open(test::shared_data(kHuskyBag), options);
  ASSERT_FALSE(data.imu_orientation().empty());
  ASSERT_TRUE(data.sensors().odometry);
  const InitialState start = initial_state(data);
  EXPECT_EQ(start.kind, StartKind::kImuOrientation);
  EXPECT_EQ(start.heading_source, "imu orientation");
  EXPECT_NEAR(start.state.v_nav.norm(), 0.178, 0.01) << "the wheel odometry's first speed";
  StartOptions refuse;
  refuse.moving_start = MovingStart::kRefuse;
  EXPECT_THROW((void)initial_state(data, refuse), Error);
}

// robot_localization's test_ekf_localization_node_bag1 fuses the wheel odometry's velocities and
// the IMU's orientation, rates and accelerations, and expects its EKF to end at (−40.0454,
// −76.9988, −2.6974) m ± 1.0452 m (the base_link position in its odom frame, which starts at the
// robot's first pose with the IMU's heading). Not ground truth: a consistency check.
TEST(HuskyBag, ImuAndWheelOdometryEndWithinRobotLocalizationsTolerance) {
  FEDNAV_REQUIRE_SHARED_DATA(kHuskyBag);
  io::DatasetOptions options;
  options.sensors_file = husky_sensors();
  const auto t0 = std::chrono::steady_clock::now();
  const io::Dataset data = io::Dataset::open(test::shared_data(kHuskyBag), options);
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "husky bag read in " << read_seconds << " s\n";
  RunConfig config;
  config.methods = {Method::kOdometryIns, Method::kOdometryGnssIns};
  const RunResult result = run(data, config);
  ASSERT_EQ(result.methods.size(), 2u);
  const MethodRun& odometry = result.methods[0];
  ASSERT_TRUE(odometry.ran) << odometry.note;
  const Eigen::Vector3d end = odometry.trajectory.poses().back().translation();
  const Eigen::Vector3d expected(-40.0454, -76.9988, -2.6974);
  std::cout << "odom-ins final position " << end.transpose() << ", " << (end - expected).norm()
            << " m from robot_localization's EKF\n";
  EXPECT_LT((end - expected).norm(), 1.0452) << end.transpose();
  EXPECT_EQ(odometry.stats.excluded_fixes[fusion::index(fusion::SubFilterKind::kOdometry)], 0u);

  // With the GNSS sub-filter: the fixes say the robot ended 13.5 m from where it started; the
  // IMU's heading has drifted the dead reckoning by some 80 m (docs/fusion.md).
  const MethodRun& gnss = result.methods[1];
  ASSERT_TRUE(gnss.ran) << gnss.note;
  const Eigen::Vector3d end_gnss = gnss.trajectory.poses().back().translation();
  std::cout << "odom-gnss-ins final position " << end_gnss.transpose() << "\n" << gnss.note << "\n";
  EXPECT_LT(end_gnss.head<2>().norm(), 25.0);
  EXPECT_GT(end.head<2>().norm(), 80.0);
}

}  // namespace
}  // namespace fednav::pipeline
