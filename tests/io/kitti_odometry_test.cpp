// KITTI odometry sequence folders: a written-then-read round trip with exact values, and the bad
// inputs the reader must refuse with the file named.
#include <fednav/core/error.hpp>
#include <fednav/io/dataset.hpp>

#include "io/dataset_folder_support.hpp"
#include "support/test_data.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

namespace fs = std::filesystem;

namespace fednav::io {
namespace {

using test_support::expect_open_error;
using test_support::write_grey_png;
using test_support::write_kitti_bin;
using test_support::write_text;
using ::testing::AllOf;
using ::testing::HasSubstr;

// Tr maps velodyne axes (x forward, y left, z up) to camera axes (x right, y down, z forward).
constexpr const char* kCalib =
    "P0: 718.856 0 607.1928 0 0 718.856 185.2157 0 0 0 1 0\n"
    "P1: 718.856 0 607.1928 -386.1448 0 718.856 185.2157 0 0 0 1 0\n"
    "P2: 718.856 0 607.1928 45.38225 0 718.856 185.2157 -0.1130887 0 0 1 0.003779761\n"
    "P3: 718.856 0 607.1928 -337.2877 0 718.856 185.2157 2.369057 0 0 1 0.004915215\n"
    "Tr: 0 -1 0 -0.004 0 0 -1 -0.076 1 0 0 -0.27\n";

/// A 3-frame sequence: scans of 2, 1, 3 points, 5x4 images, poses moving 1 m along z per frame.
fs::path write_sequence(const std::string& name) {
  const fs::path dir = test::scratch_dir(name);
  write_text(dir / "times.txt", "0.000000e+00\n1.036432e-01\n2.072865e-01\n");
  write_text(dir / "calib.txt", kCalib);
  write_text(dir / "poses.txt",
             "1 0 0 0 0 1 0 0 0 0 1 0\n"
             "1 0 0 0.5 0 1 0 -0.25 0 0 1 1\n"
             "0 -1 0 1 1 0 0 0 0 0 1 2\n");
  write_kitti_bin(dir / "velodyne" / "000000.bin", {1.5F, -2.25F, 0.125F, 0.5F, 10.0F, 0.0F, -1.0F, 0.0F});
  write_kitti_bin(dir / "velodyne" / "000001.bin", {3.0F, 4.0F, 5.0F, 0.75F});
  write_kitti_bin(dir / "velodyne" / "000002.bin", {1, 1, 1, 0.1F, 2, 2, 2, 0.2F, 3, 3, 3, 0.3F});
  for (int k = 0; k < 3; ++k) write_grey_png(dir / "image_0" / ("00000" + std::to_string(k) + ".png"), 5, 4, 10 * k);
  return dir;
}

TEST(KittiOdometry, RoundTripExactValues) {
  const fs::path dir = write_sequence("kitti_odometry_rt");
  const Dataset d = Dataset::open(dir.string());
  EXPECT_EQ(d.layout(), DatasetLayout::kitti_odometry);
  EXPECT_EQ(d.lidar_format(), ScanFormat::kitti_bin);
  ASSERT_EQ(d.lidar_index().size(), 3U);
  ASSERT_EQ(d.camera_index().size(), 3U);
  EXPECT_EQ(d.lidar_index()[1].time, 1.036432e-01);
  EXPECT_EQ(d.camera_index()[2].time, 2.072865e-01);
  EXPECT_TRUE(d.imu().empty());
  EXPECT_FALSE(d.sensors().imu.has_value());

  const LidarScan scan = d.load_lidar_scan(0);
  EXPECT_EQ(scan.time, 0.0);
  ASSERT_EQ(scan.points.size(), 2U);
  EXPECT_EQ(scan.points[0].x, 1.5F);
  EXPECT_EQ(scan.points[0].y, -2.25F);
  EXPECT_EQ(scan.points[0].z, 0.125F);
  EXPECT_EQ(scan.points[0].intensity, 0.5F);
  EXPECT_EQ(scan.points[1].x, 10.0F);
  EXPECT_EQ(scan.points[1].z, -1.0F);
  EXPECT_EQ(d.load_lidar_scan(2).points.size(), 3U);
  EXPECT_EQ(d.load_lidar_scan(2).points[2].intensity, 0.3F);

  ASSERT_TRUE(d.sensors().camera.has_value());
  const CameraInfo& cam = *d.sensors().camera;
  EXPECT_EQ(cam.fx, 718.856);
  EXPECT_EQ(cam.fy, 718.856);
  EXPECT_EQ(cam.cx, 607.1928);
  EXPECT_EQ(cam.cy, 185.2157);
  EXPECT_EQ(cam.width, 5);
  EXPECT_EQ(cam.height, 4);
  EXPECT_NEAR(cam.rate_hz, 1.0 / 0.1036432, 1e-3);
  EXPECT_LT((cam.T_body_sensor.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-15);  // body = cam0
  const CameraFrame frame = d.load_camera_frame(1);
  EXPECT_EQ(frame.width, 5);
  EXPECT_EQ(frame.pixels[3], 13);

  // T_body_lidar = Tr: the velodyne's forward axis is the camera's z; its origin at -R^T t.
  ASSERT_TRUE(d.sensors().lidar.has_value());
  const SE3& T_cam_velo = d.sensors().lidar->T_body_sensor;
  EXPECT_LT((T_cam_velo.rotation() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_LT((T_cam_velo.translation() - Eigen::Vector3d(-0.004, -0.076, -0.27)).norm(), 1e-15);
  EXPECT_EQ(d.sensors().lidar->beams, 64);

  ASSERT_EQ(d.groundtruth().size(), 3U);
  EXPECT_EQ(d.groundtruth()[1].time, 1.036432e-01);
  EXPECT_EQ(d.groundtruth()[1].T_world_body.translation(), Eigen::Vector3d(0.5, -0.25, 1.0));
  EXPECT_LT((d.groundtruth()[2].T_world_body.rotation() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(),
            1e-12);
}

TEST(KittiOdometry, StreamMergesScansAndImagesInTimeOrder) {
  const Dataset d = Dataset::open(write_sequence("kitti_odometry_stream").string());
  DatasetStream stream = d.stream();
  std::vector<std::size_t> kinds;
  while (auto m = stream.next()) kinds.push_back(m->index());
  EXPECT_EQ(kinds, (std::vector<std::size_t>{1, 2, 1, 2, 1, 2}));  // LiDAR before camera at equal times
}

TEST(KittiOdometry, AnySubsetOfSensorsLoads) {
  fs::path dir = write_sequence("kitti_odometry_scans_only");
  fs::remove_all(dir / "image_0");
  Dataset d = Dataset::open(dir.string());
  EXPECT_TRUE(d.sensors().lidar.has_value());
  EXPECT_FALSE(d.sensors().camera.has_value());
  EXPECT_THAT(d.notes(), ::testing::Contains(HasSubstr("no image_0")));
  EXPECT_EQ(d.groundtruth().size(), 3U);

  dir = write_sequence("kitti_odometry_images_only");
  fs::remove_all(dir / "velodyne");
  fs::remove(dir / "poses.txt");
  d = Dataset::open(dir.string());
  EXPECT_FALSE(d.sensors().lidar.has_value());
  EXPECT_TRUE(d.sensors().camera.has_value());
  EXPECT_TRUE(d.groundtruth().empty());
  EXPECT_THAT(d.notes(), ::testing::Contains(HasSubstr("no poses.txt")));

  // Scans without calib.txt: body = velodyne, and cam0 poses cannot be used.
  dir = write_sequence("kitti_odometry_no_calib");
  fs::remove_all(dir / "image_0");
  fs::remove(dir / "calib.txt");
  d = Dataset::open(dir.string());
  EXPECT_LT((d.sensors().lidar->T_body_sensor.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-15);
  EXPECT_TRUE(d.groundtruth().empty());
  EXPECT_THAT(d.notes(), ::testing::Contains(HasSubstr("no ground truth")));
}

TEST(KittiOdometry, CountsThatDoNotMatchAreErrors) {
  fs::path dir = write_sequence("kitti_odometry_extra_time");
  write_text(dir / "times.txt", "0\n0.1\n0.2\n0.3\n");
  expect_open_error<FileError>(dir, (dir / "times.txt").string(), "has 4 times but");

  dir = write_sequence("kitti_odometry_missing_scan");
  fs::remove(dir / "velodyne" / "000001.bin");
  expect_open_error<FileError>(dir, (dir / "times.txt").string(), "has 3 times but");

  dir = write_sequence("kitti_odometry_poses_count");
  write_text(dir / "poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n");
  expect_open_error<FileError>(dir, (dir / "poses.txt").string(), "has 1 poses but times.txt has 3");
}

TEST(KittiOdometry, MalformedOrNonMonotonicLinesAreErrors) {
  fs::path dir = write_sequence("kitti_odometry_bad_time");
  write_text(dir / "times.txt", "0\nabc\n0.2\n");
  expect_open_error<ParseError>(dir, (dir / "times.txt").string() + ":2", "not a number");

  dir = write_sequence("kitti_odometry_backwards");
  write_text(dir / "times.txt", "0\n0.2\n0.1\n");
  expect_open_error<ParseError>(dir, (dir / "times.txt").string() + ":3", "goes back in time");

  dir = write_sequence("kitti_odometry_bad_pose");
  write_text(dir / "poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n1 0 0 0 0 1 0 0 0 0 1 0\n");
  expect_open_error<ParseError>(dir, (dir / "poses.txt").string() + ":2", "expected 12 columns");

  dir = write_sequence("kitti_odometry_bad_calib");
  write_text(dir / "calib.txt", std::string(kCalib) + "Tr2 1 2\n");
  expect_open_error<ParseError>(dir, (dir / "calib.txt").string() + ":6", "KEY: values");

  dir = write_sequence("kitti_odometry_short_p0");
  write_text(dir / "calib.txt", "P0: 718.856 0 607.1928 0 0 718.856\nTr: 1 0 0 0 0 1 0 0 0 0 1 0\n");
  expect_open_error<ParseError>(dir, (dir / "calib.txt").string() + ":1", "P0: expected 12 numbers, got 6");

  dir = write_sequence("kitti_odometry_truncated_scan");
  write_text(dir / "velodyne" / "000001.bin", "0123456789");
  const Dataset d = Dataset::open(dir.string());  // scans are read on demand
  EXPECT_THAT([&] { (void)d.load_lidar_scan(1); },
              ::testing::ThrowsMessage<FileError>(HasSubstr((dir / "velodyne" / "000001.bin").string())));
}

TEST(KittiOdometry, ImagesWithoutCalibrationAreAnError) {
  const fs::path dir = write_sequence("kitti_odometry_images_no_calib");
  fs::remove(dir / "calib.txt");
  expect_open_error<FileError>(dir, (dir / "calib.txt").string(), "image_0/ needs its intrinsics P0");
}

}  // namespace
}  // namespace fednav::io
