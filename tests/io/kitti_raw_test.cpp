// KITTI raw drive folders: a written-then-read round trip (OXTS IMU and reference, scans with
// start stamps, rectified images, calibration in the day's folder) and the bad inputs.
#include <fednav/core/error.hpp>
#include <fednav/io/dataset.hpp>

#include "io/dataset_folder_support.hpp"
#include "support/test_data.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

namespace fs = std::filesystem;

namespace fednav::io {
namespace {

using test_support::expect_open_error;
using test_support::write_grey_png;
using test_support::write_kitti_bin;
using test_support::write_text;
using ::testing::AllOf;
using ::testing::HasSubstr;

// 2011-09-26 13:02:25 read as UTC is 1317042145 s after 1970-01-01 (Python's calendar.timegm).
constexpr double kT0 = 1317042145.0;

/// One OXTS line: position (lat, lon, alt), attitude (roll 0, pitch 0, yaw), then `rest`: vn ve
/// vf vl vu ax ay az af al au wx wy wz wf wl wu and the 7 status fields.
std::string oxts_line(const std::string& lat_lon_alt, const std::string& yaw, const std::string& rest) {
  return lat_lon_alt + " 0 0 " + yaw + " " + rest + "\n";
}

/// A day folder with the three calibration files and a `_sync` drive of 2 frames.
fs::path write_drive(const std::string& name) {
  const fs::path day = fs::path(test::scratch_dir(name)) / "2011_09_26";
  const fs::path drive = day / "2011_09_26_drive_0001_sync";
  write_text(day / "calib_imu_to_velo.txt", "calib_time: 25-May-2012 16:47:16\nR: 1 0 0 0 1 0 0 0 1\nT: -0.8 0 0.3\n");
  write_text(day / "calib_velo_to_cam.txt",
             "calib_time: 15-Mar-2012 11:37:16\nR: 0 -1 0 0 0 -1 1 0 0\nT: 0 -0.08 -0.27\n"
             "delta_f: 0 0\ndelta_c: 0 0\n");
  write_text(day / "calib_cam_to_cam.txt",
             "calib_time: 09-Jan-2012 13:57:47\ncorner_dist: 9.950000e-02\nS_00: 1392 512\n"
             "K_00: 984.2439 0 690 0 980.8141 233.1966 0 0 1\n"
             "D_00: -0.3728755 0.2037299 0.002219027 0.001383707 -0.07233722\n"
             "R_00: 1 0 0 0 1 0 0 0 1\nT_00: 0 0 0\nS_rect_00: 1242 375\n"
             "R_rect_00: 1 0 0 0 1 0 0 0 1\n"
             "P_rect_00: 721.5377 0 609.5593 0 0 721.5377 172.854 0 0 0 1 0\n");
  write_text(drive / "oxts" / "timestamps.txt", "2011-09-26 13:02:25.951199337\n2011-09-26 13:02:26.061279744\n");
  write_text(drive / "oxts" / "data" / "0000000000.txt",
             oxts_line("0 0 100", "0", "1 2 9 9 0.5 0.1 0.2 9.81 7 7 7 0.01 0.02 0.03 8 8 8 0.1 0.1 4 10 5 5 5"));
  write_text(drive / "oxts" / "data" / "0000000001.txt",
             oxts_line("0 1e-5 102", "1.5707963267948966",
                       "2 3 9 9 1.5 1.1 0.2 9.81 7 7 7 0.01 0.02 1.03 8 8 8 0.1 0.1 4 10 5 5 5"));
  write_text(drive / "velodyne_points" / "timestamps_start.txt",
             "2011-09-26 13:02:25.912520074\n2011-09-26 13:02:26.016000000\n");
  write_text(drive / "velodyne_points" / "timestamps_end.txt",
             "2011-09-26 13:02:26.017000000\n2011-09-26 13:02:26.120000000\n");
  write_text(drive / "velodyne_points" / "timestamps.txt",
             "2011-09-26 13:02:25.964389445\n2011-09-26 13:02:26.068000000\n");
  write_kitti_bin(drive / "velodyne_points" / "data" / "0000000000.bin", {7.0F, -0.5F, 0.25F, 0.0F});
  write_kitti_bin(drive / "velodyne_points" / "data" / "0000000001.bin", {8.0F, -0.5F, 0.25F, 1.0F});
  write_text(drive / "image_00" / "timestamps.txt", "2011-09-26 13:02:25.964389445\n2011-09-26 13:02:26.068000000\n");
  write_grey_png(drive / "image_00" / "data" / "0000000000.png", 6, 3);
  write_grey_png(drive / "image_00" / "data" / "0000000001.png", 6, 3);
  return drive;
}

TEST(KittiRaw, RoundTripExactValues) {
  const fs::path drive = write_drive("kitti_raw_rt");
  const Dataset d = Dataset::open(drive.string());
  EXPECT_EQ(d.layout(), DatasetLayout::kitti_raw);

  // IMU: body-axis rates and accelerations, stamps of oxts/timestamps.txt.
  ASSERT_EQ(d.imu().size(), 2U);
  EXPECT_NEAR(d.imu()[0].time, kT0 + 0.951199337, 1e-6);
  EXPECT_NEAR(d.imu()[1].time - d.imu()[0].time, 0.110080407, 1e-6);
  EXPECT_EQ(d.imu()[1].specific_force, Eigen::Vector3d(1.1, 0.2, 9.81));
  EXPECT_EQ(d.imu()[1].angular_velocity, Eigen::Vector3d(0.01, 0.02, 1.03));
  ASSERT_TRUE(d.sensors().imu.has_value());

  // Reference: Mercator at latitude 0 (scale 1): 1e-5 deg of longitude is R * 1e-5 * pi / 180 east.
  ASSERT_EQ(d.groundtruth().size(), 2U);
  EXPECT_LT(d.groundtruth()[0].T_world_body.translation().norm(), 1e-12);
  const Eigen::Vector3d east(6378137.0 * 1e-5 * std::numbers::pi / 180.0, 0.0, 2.0);
  EXPECT_LT((d.groundtruth()[1].T_world_body.translation() - east).norm(), 1e-9);
  EXPECT_LT((d.groundtruth()[1].T_world_body.rotation() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(),
            1e-12);                                                       // yaw 90 deg: forward is north
  EXPECT_EQ(d.groundtruth()[1].v_world, Eigen::Vector3d(3.0, 2.0, 1.5));  // (ve, vn, vu)

  // Scans at their start stamps; velodyne at T_velo_imu^-1 = +0.8 m forward, -0.3 m up of the IMU.
  ASSERT_EQ(d.lidar_index().size(), 2U);
  EXPECT_NEAR(d.lidar_index()[0].time, kT0 + 0.912520074, 1e-6);
  EXPECT_EQ(d.load_lidar_scan(1).points.at(0).x, 8.0F);
  EXPECT_EQ(d.load_lidar_scan(1).points.at(0).intensity, 1.0F);
  ASSERT_TRUE(d.sensors().lidar.has_value());
  EXPECT_LT((d.sensors().lidar->T_body_sensor.translation() - Eigen::Vector3d(0.8, 0, -0.3)).norm(), 1e-15);

  // Camera: P_rect_00; its origin 0.27 m ahead and 0.08 m below the velodyne; z looks forward.
  ASSERT_TRUE(d.sensors().camera.has_value());
  const CameraInfo& cam = *d.sensors().camera;
  EXPECT_EQ(cam.fx, 721.5377);
  EXPECT_EQ(cam.cx, 609.5593);
  EXPECT_EQ(cam.cy, 172.854);
  EXPECT_EQ(cam.width, 6);
  EXPECT_EQ(cam.distortion, (std::array<double, 4>{0, 0, 0, 0}));
  EXPECT_LT((cam.T_body_sensor.translation() - Eigen::Vector3d(1.07, 0.0, -0.38)).norm(), 1e-12);
  EXPECT_LT((cam.T_body_sensor.rotation() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_EQ(d.load_camera_frame(1).pixels.size(), 18U);
}

TEST(KittiRaw, CalibrationBesideTheDriveAndAnySubset) {
  const fs::path drive = write_drive("kitti_raw_subset");
  fs::rename(drive.parent_path() / "calib_cam_to_cam.txt", drive / "calib_cam_to_cam.txt");
  fs::remove_all(drive / "oxts");
  const Dataset d = Dataset::open(drive.string());
  EXPECT_FALSE(d.sensors().imu.has_value());
  EXPECT_TRUE(d.groundtruth().empty());
  // Without the IMU the body is the velodyne.
  EXPECT_LT((d.sensors().lidar->T_body_sensor.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-15);
  EXPECT_LT((d.sensors().camera->T_body_sensor.translation() - Eigen::Vector3d(0.27, 0.0, -0.08)).norm(), 1e-12);
  EXPECT_THAT(d.notes(), ::testing::Contains(HasSubstr("body frame = the velodyne")));
}

TEST(KittiRaw, ListedFrameWithoutFileIsSkippedWithANote) {
  const fs::path drive = write_drive("kitti_raw_missing_scan");
  fs::remove(drive / "velodyne_points" / "data" / "0000000000.bin");
  const Dataset d = Dataset::open(drive.string());
  ASSERT_EQ(d.lidar_index().size(), 1U);
  EXPECT_NEAR(d.lidar_index()[0].time, kT0 + 1.016, 1e-6);
  EXPECT_THAT(d.notes(), ::testing::Contains(HasSubstr("1 of the 2 frames")));
}

TEST(KittiRaw, BadInputIsAnErrorNamingTheFile) {
  fs::path drive = write_drive("kitti_raw_short_oxts");
  write_text(drive / "oxts" / "data" / "0000000001.txt", "0 0 0 0 0 0 0 0\n");
  expect_open_error<ParseError>(drive, (drive / "oxts" / "data" / "0000000001.txt").string() + ":1",
                                "expected 30 numbers");

  drive = write_drive("kitti_raw_backwards");
  write_text(drive / "image_00" / "timestamps.txt", "2011-09-26 13:02:26.0\n2011-09-26 13:02:25.9\n");
  expect_open_error<ParseError>(drive, (drive / "image_00" / "timestamps.txt").string() + ":2", "goes back in time");

  drive = write_drive("kitti_raw_bad_stamp");
  write_text(drive / "velodyne_points" / "timestamps_start.txt", "2011-09-26 13:02:25.9\n2011/09/26 13:02:26\n");
  expect_open_error<ParseError>(drive, (drive / "velodyne_points" / "timestamps_start.txt").string() + ":2",
                                "is not a stamp");

  drive = write_drive("kitti_raw_extra_scan");
  write_kitti_bin(drive / "velodyne_points" / "data" / "0000000002.bin", {1, 2, 3, 4});
  expect_open_error<FileError>(drive, (drive / "velodyne_points" / "timestamps_start.txt").string(),
                               "too few for frame 2");

  drive = write_drive("kitti_raw_no_cam_calib");
  fs::remove(drive.parent_path() / "calib_cam_to_cam.txt");
  expect_open_error<FileError>(drive, (drive / "calib_cam_to_cam.txt").string(), "image_00 needs its intrinsics");

  drive = write_drive("kitti_raw_no_imu_calib");
  fs::remove(drive.parent_path() / "calib_imu_to_velo.txt");
  expect_open_error<FileError>(drive, "calib_imu_to_velo.txt", "T_velo_imu");
}

TEST(KittiRaw, UnrectifiedImagesWithK3AreRefused) {
  const fs::path sync = write_drive("kitti_raw_extract");
  const fs::path extract = sync.parent_path() / "2011_09_26_drive_0001_extract";
  fs::rename(sync, extract);
  expect_open_error<FileError>(extract, "calib_cam_to_cam.txt", "k3");
}

}  // namespace
}  // namespace fednav::io
