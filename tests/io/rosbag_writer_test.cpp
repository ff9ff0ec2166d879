// A dataset folder written as a ROS 1 bag reads back with the same contents: the same times to the
// bit, the same IMU samples, points and pixels, the intrinsics, the extrinsics through /tf_static,
// the ground truth and the IMU's noise figures from the sensors file beside the bag.
#include <fednav/core/error.hpp>
#include <fednav/core/euler.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/io/dataset_writer.hpp>
#include <fednav/io/rosbag_writer.hpp>

#include "support/test_data.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

namespace fednav::io {
namespace {

SensorsInfo small_rig() {
  SensorsInfo s;
  s.imu = ImuInfo{};
  s.imu->rate_hz = 200.0;
  s.imu->gyroscope_noise_density = 1.7e-4;
  s.imu->accelerometer_random_walk = 4e-4;
  s.lidar = LidarInfo{};
  s.lidar->T_body_sensor = SE3(from_euler_zyx({0.3, -0.02, 0.01}), Eigen::Vector3d(0.1, -0.05, 0.45));
  s.camera = CameraInfo{};
  s.camera->width = 16, s.camera->height = 12;
  s.camera->fx = 11.5, s.camera->fy = 11.25, s.camera->cx = 7.5, s.camera->cy = 5.75;
  s.camera->distortion = {-0.12, 0.02, 5e-4, -3e-4};
  s.camera->T_body_sensor = SE3(from_euler_zyx({-1.5, 0.0, -1.6}), Eigen::Vector3d(0.12, 0.0, 0.2));
  return s;
}

// Two seconds starting at t = 0 (as the simulator starts), 200 Hz IMU, 10 Hz scans, 30 Hz images.
std::string write_small_folder(const std::string& dir) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  DatasetWriter w(dir, small_rig());
  for (int k = 0; k <= 400; ++k) {
    const Time t = from_nanoseconds(5'000'000LL * k);
    w.add_imu({t, Eigen::Vector3d(u(rng), u(rng), u(rng)), Eigen::Vector3d(u(rng), u(rng), 9.81 + u(rng))});
    NavState gt;
    gt.time = t;
    gt.T_world_body = SE3(from_euler_zyx({0.01 * k, 0.001 * k, 0.0}), Eigen::Vector3d(0.002 * k, 4.0, 0.1));
    gt.v_world = Eigen::Vector3d(0.4, 0.01 * u(rng), 0.0);
    w.add_groundtruth(gt);
  }
  for (int k = 0; k < 20; ++k) {
    LidarScan scan;
    scan.time = from_nanoseconds(100'000'000LL * k);
    for (int i = 0; i < 50; ++i) {
      scan.points.push_back({static_cast<float>(u(rng) * 10), static_cast<float>(u(rng) * 10),
                             static_cast<float>(u(rng)), static_cast<float>(0.5 + 0.5 * u(rng)),
                             static_cast<std::uint16_t>(i % 16), 0.002f * i});
    }
    w.add_lidar_scan(scan);
  }
  for (int k = 0; k < 60; ++k) {
    CameraFrame f;
    f.time = from_nanoseconds(33'333'333LL * k);
    f.width = 16, f.height = 12;
    for (int i = 0; i < 16 * 12; ++i) f.pixels.push_back(static_cast<std::uint8_t>((i * 7 + k * 13) % 256));
    w.add_camera_frame(f);
  }
  w.finish();
  return dir;
}

void expect_same_pose(const SE3& a, const SE3& b) {
  EXPECT_LT((a.translation() - b.translation()).norm(), 1e-12);
  EXPECT_LT((a.rotation().matrix() - b.rotation().matrix()).norm(), 1e-12);
}

TEST(RosbagWriter, FolderAndBagHaveTheSameContents) {
  if (!rosbag_supported()) GTEST_SKIP() << "fednav was built without ROS 1 bag support";
  const std::string dir = test::scratch_dir("rosbag_writer");
  const Dataset folder = Dataset::open(write_small_folder(dir + "/folder"));
  const RosbagWriteResult w = write_rosbag(folder, dir + "/small.bag");
  EXPECT_EQ(w.imu, 401U);
  EXPECT_EQ(w.lidar, 20U);
  EXPECT_EQ(w.camera, 60U);
  EXPECT_EQ(w.sensors_yaml, dir + "/small.sensors.yaml");
  const Dataset bag = Dataset::open(dir + "/small.bag");

  ASSERT_EQ(bag.imu().size(), folder.imu().size());
  for (std::size_t k = 0; k < folder.imu().size(); ++k) {
    EXPECT_EQ(bag.imu()[k].time, folder.imu()[k].time) << k;
    EXPECT_EQ(bag.imu()[k].angular_velocity, folder.imu()[k].angular_velocity) << k;
    EXPECT_EQ(bag.imu()[k].specific_force, folder.imu()[k].specific_force) << k;
  }
  ASSERT_EQ(bag.lidar_index().size(), folder.lidar_index().size());
  for (std::size_t k = 0; k < folder.lidar_index().size(); ++k) {
    const LidarScan a = folder.load_lidar_scan(k), b = bag.load_lidar_scan(k);
    EXPECT_EQ(b.time, a.time);
    ASSERT_EQ(b.points.size(), a.points.size());
    for (std::size_t i = 0; i < a.points.size(); ++i) {
      EXPECT_EQ(b.points[i].x, a.points[i].x);
      EXPECT_EQ(b.points[i].z, a.points[i].z);
      EXPECT_EQ(b.points[i].intensity, a.points[i].intensity);
      EXPECT_EQ(b.points[i].ring, a.points[i].ring);
      EXPECT_EQ(b.points[i].time_offset, a.points[i].time_offset);
    }
  }
  ASSERT_EQ(bag.camera_index().size(), folder.camera_index().size());
  for (std::size_t k = 0; k < folder.camera_index().size(); k += 7) {
    const CameraFrame a = folder.load_camera_frame(k), b = bag.load_camera_frame(k);
    EXPECT_EQ(b.time, a.time);
    EXPECT_EQ(b.pixels, a.pixels);
  }
  ASSERT_EQ(bag.groundtruth().size(), folder.groundtruth().size());
  for (std::size_t k = 0; k < folder.groundtruth().size(); ++k) {
    EXPECT_EQ(bag.groundtruth()[k].time, folder.groundtruth()[k].time);
    expect_same_pose(bag.groundtruth()[k].T_world_body, folder.groundtruth()[k].T_world_body);
    EXPECT_LT((bag.groundtruth()[k].v_world - folder.groundtruth()[k].v_world).norm(), 1e-12);
  }

  const SensorsInfo& a = folder.sensors();
  const SensorsInfo& b = bag.sensors();
  ASSERT_TRUE(b.imu && b.lidar && b.camera);
  EXPECT_EQ(b.imu->gyroscope_noise_density, a.imu->gyroscope_noise_density);
  EXPECT_EQ(b.imu->accelerometer_random_walk, a.imu->accelerometer_random_walk);
  EXPECT_NEAR(b.imu->rate_hz, 200.0, 1e-6);
  expect_same_pose(b.lidar->T_body_sensor, a.lidar->T_body_sensor);
  expect_same_pose(b.camera->T_body_sensor, a.camera->T_body_sensor);
  EXPECT_EQ(b.camera->width, 16);
  EXPECT_EQ(b.camera->fx, a.camera->fx);
  EXPECT_EQ(b.camera->cy, a.camera->cy);
  EXPECT_EQ(b.camera->distortion, a.camera->distortion);
}

TEST(RosbagWriter, OdometryBagHoldsTheTrajectory) {
  if (!rosbag_supported()) GTEST_SKIP() << "fednav was built without ROS 1 bag support";
  const std::string dir = test::scratch_dir("rosbag_writer_odometry");
  Trajectory trajectory;
  for (int k = 0; k < 10; ++k)
    trajectory.push_back(1.0 + 0.05 * k, SE3(from_euler_zyx({0.1 * k, 0.0, 0.0}), Eigen::Vector3d(k, 2.0 * k, 0.5)));
  write_odometry_bag(dir + "/fused.bag", {{"/fednav/groundtruth/odom", &trajectory}}, "odom", "base_link");
  // Read back as a dataset: an Odometry topic named like ground truth is its ground truth.
  const Dataset d = Dataset::open(dir + "/fused.bag");
  ASSERT_EQ(d.groundtruth().size(), 10U);
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_EQ(d.groundtruth()[k].time, from_nanoseconds(std::llround(trajectory.time(k) * 1e9)));
    expect_same_pose(d.groundtruth()[k].T_world_body, trajectory.pose(k));
  }
}

TEST(RosbagWriter, UnwritablePathIsAnErrorNamingIt) {
  if (!rosbag_supported()) GTEST_SKIP() << "fednav was built without ROS 1 bag support";
  const std::string dir = test::scratch_dir("rosbag_writer_bad");
  const Dataset folder = Dataset::open(write_small_folder(dir + "/folder"));
  const std::string path = dir + "/no/such/folder/x.bag";
  try {
    (void)write_rosbag(folder, path);
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_THAT(e.what(), ::testing::HasSubstr("cannot write the bag"));
  }
}

}  // namespace
}  // namespace fednav::io
