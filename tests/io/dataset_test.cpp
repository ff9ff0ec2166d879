// Dataset I/O: file formats round-trip, and real EuRoC MAV recordings load unchanged.
#include <fednav/core/error.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/io/dataset_writer.hpp>
#include <fednav/io/image_png.hpp>
#include <fednav/io/lidar_bin.hpp>
#include <fednav/io/sensors_yaml.hpp>

#include "support/test_data.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace fednav::io {
namespace {

using ::testing::HasSubstr;

TEST(LidarBin, RoundTripAndBadSize) {
  const std::string dir = test::scratch_dir("lidar_bin");
  const std::vector<LidarPoint> points{{1.5F, -2.0F, 0.25F, 0.5F, 3, 0.01F}, {0, 0, 0, 0, 15, 0.099F}};
  write_lidar_bin(dir + "/a.bin", points);
  EXPECT_EQ(fs::file_size(dir + "/a.bin"), 48U);
  const auto back = read_lidar_bin(dir + "/a.bin");
  ASSERT_EQ(back.size(), 2U);
  EXPECT_EQ(back[0].x, 1.5F);
  EXPECT_EQ(back[0].ring, 3);
  EXPECT_EQ(back[1].time_offset, 0.099F);
  std::ofstream(dir + "/bad.bin", std::ios::binary) << "0123456789";
  EXPECT_THAT([&] { (void)read_lidar_bin(dir + "/bad.bin"); },
              ::testing::ThrowsMessage<FileError>(HasSubstr("multiple of 24")));
}

TEST(ImagePng, GreyRoundTrip) {
  const std::string dir = test::scratch_dir("png");
  Image8 image{7, 3, 1, {}};
  for (int i = 0; i < 21; ++i) image.pixels.push_back(static_cast<std::uint8_t>(i * 12));
  write_png(dir + "/a.png", image);
  const Image8 back = read_png_grey(dir + "/a.png");
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.pixels, image.pixels);
  EXPECT_THROW((void)read_png_grey(dir + "/missing.png"), FileError);
}

TEST(SensorsYaml, RoundTripAndStrictKeys) {
  const std::string dir = test::scratch_dir("sensors_yaml");
  SensorsInfo s;
  s.imu = ImuInfo{};
  s.imu->gyroscope_noise_density = 1.745e-4;
  s.camera = CameraInfo{};
  s.camera->fx = 460.5;
  s.camera->fy = 461.0;
  s.camera->distortion = {-0.1, 0.02, 1e-4, -2e-4};
  s.camera->T_body_sensor = SE3(SO3::rot_z(0.3), Eigen::Vector3d(0.1, 0.2, 0.3));
  s.lidar = LidarInfo{};
  s.odometry = MountingInfo{SE3(SO3::rot_z(-1.2), Eigen::Vector3d(-0.3, -0.52, 0.0))};
  write_sensors_yaml(dir + "/sensors.yaml", s);
  const SensorsInfo back = read_sensors_yaml(dir + "/sensors.yaml");
  ASSERT_TRUE(back.imu && back.camera && back.lidar && back.odometry);
  EXPECT_FALSE(back.gnss);
  EXPECT_LT((back.odometry->T_body_sensor.matrix() - s.odometry->T_body_sensor.matrix()).norm(), 1e-12);
  EXPECT_FALSE(back.mag);
  EXPECT_EQ(back.imu->gyroscope_noise_density, 1.745e-4);
  EXPECT_EQ(back.camera->fx, 460.5);
  EXPECT_EQ(back.camera->distortion[3], -2e-4);
  EXPECT_LT((back.camera->T_body_sensor.matrix() - s.camera->T_body_sensor.matrix()).norm(), 1e-12);
  std::ofstream(dir + "/sensors.yaml", std::ios::app) << "  colour: blue\n";
  EXPECT_THAT([&] { (void)read_sensors_yaml(dir + "/sensors.yaml"); },
              ::testing::ThrowsMessage<Error>(HasSubstr("odometry0.colour")));  // the last section
}

TEST(Dataset, WriterOutputReadsBack) {
  const std::string dir = test::scratch_dir("dataset_rw");
  SensorsInfo s;
  s.imu = ImuInfo{};
  s.lidar = LidarInfo{};
  s.camera = CameraInfo{};
  s.camera->fx = s.camera->fy = 100.0;
  {
    DatasetWriter w(dir, s);
    for (int k = 0; k < 5; ++k) {
      w.add_imu({k * 0.005, Eigen::Vector3d(0, 0, k), Eigen::Vector3d(0, 0, 9.81)});
      NavState n;
      n.time = k * 0.005;
      w.add_groundtruth(n);
    }
    w.add_lidar_scan({0.0, {{1, 2, 3, 0.5F, 1, 0.0F}}});
    w.add_camera_frame({0.01, 2, 2, {0, 64, 128, 255}});
    w.finish();
  }
  const Dataset d = Dataset::open(dir);
  EXPECT_EQ(d.imu().size(), 5U);
  EXPECT_EQ(d.groundtruth().size(), 5U);
  EXPECT_EQ(d.load_lidar_scan(0).points.front().y, 2.0F);
  EXPECT_EQ(d.load_camera_frame(0).pixels, (std::vector<std::uint8_t>{0, 64, 128, 255}));
  DatasetStream stream = d.stream();
  std::vector<std::size_t> kinds;
  while (auto m = stream.next()) kinds.push_back(m->index());
  // IMU 0, LiDAR 0 (IMU first at equal times), IMU 5 ms, IMU 10 ms, camera 10 ms, IMU 15 ms, IMU 20 ms.
  EXPECT_EQ(kinds, (std::vector<std::size_t>{0, 1, 0, 0, 2, 0, 0}));
}

TEST(Dataset, NotADatasetIsAnError) {
  EXPECT_THAT([] { (void)Dataset::open(test::scratch_dir("empty_dataset")); },
              ::testing::ThrowsMessage<FileError>(HasSubstr("not a dataset")));
}

// A EuRoC MAV folder assembled from the real pieces in ../shared/data (links, files unchanged).
TEST(Dataset, ReadsARealEurocRecording) {
  FEDNAV_REQUIRE_SHARED_DATA("vision/euroc_V1_01_easy_micro/cam0/data.csv");
  FEDNAV_REQUIRE_SHARED_DATA("imu/euroc_V1_01_easy/imu0_data.csv");
  const fs::path mav0 = fs::path(test::scratch_dir("euroc_v101")) / "mav0";
  fs::create_directories(mav0 / "imu0");
  fs::create_directories(mav0 / "state_groundtruth_estimate0");
  fs::create_symlink(test::shared_data("imu/euroc_V1_01_easy/imu0_data.csv"), mav0 / "imu0" / "data.csv");
  fs::create_symlink(test::shared_data("imu/euroc_V1_01_easy/imu0_sensor.yaml"), mav0 / "imu0" / "sensor.yaml");
  fs::create_directory_symlink(test::shared_data("vision/euroc_V1_01_easy_micro/cam0"), mav0 / "cam0");
  fs::create_symlink(test::shared_data("vision/euroc_V1_01_easy_micro/groundtruth_V1_01_easy_vicon2gt.csv"),
                     mav0 / "state_groundtruth_estimate0" / "data.csv");

  const Dataset d = Dataset::open(mav0.parent_path().string());
  EXPECT_EQ(d.layout(), DatasetLayout::euroc);
  EXPECT_EQ(d.imu().size(), 29120U);
  EXPECT_NEAR(d.imu().front().time, 1403715273.262, 1e-3);
  ASSERT_TRUE(d.sensors().imu.has_value());
  EXPECT_NEAR(d.sensors().imu->gyroscope_noise_density, 1.6968e-04, 1e-12);
  ASSERT_TRUE(d.sensors().camera.has_value());
  EXPECT_EQ(d.sensors().camera->width, 752);
  EXPECT_NEAR(d.sensors().camera->fx, 458.654, 1e-9);
  EXPECT_NEAR(d.sensors().camera->distortion[0], -0.28340811, 1e-12);
  EXPECT_NEAR(d.sensors().camera->T_body_sensor.translation().x(), -0.0216401454975, 1e-12);
  // 95 frames are listed, 10 are present: the rest are skipped with a note.
  EXPECT_EQ(d.camera_index().size(), 10U);
  ASSERT_EQ(d.notes().size(), 1U);
  EXPECT_THAT(d.notes().front(), HasSubstr("85 listed files are missing"));
  const CameraFrame frame = d.load_camera_frame(0);
  EXPECT_EQ(frame.width, 752);
  EXPECT_EQ(frame.height, 480);
  EXPECT_EQ(d.groundtruth().size(), 2895U);  // 2896 lines with the header
  EXPECT_FALSE(d.sensors().lidar.has_value());
}

}  // namespace
}  // namespace fednav::io

namespace fednav::io {
namespace {

// The real EuRoC micro folder has only cam0 (no IMU, no mav0/): it opens as a camera-only dataset.
TEST(Dataset, ReadsARealEurocFolderWithOnlyACamera) {
  FEDNAV_REQUIRE_SHARED_DATA("vision/euroc_V1_01_easy_micro/cam0/sensor.yaml");
  const Dataset d = Dataset::open(test::shared_data("vision/euroc_V1_01_easy_micro"));
  EXPECT_EQ(d.layout(), DatasetLayout::euroc);
  EXPECT_FALSE(d.sensors().imu.has_value());
  EXPECT_TRUE(d.imu().empty());
  ASSERT_TRUE(d.sensors().camera.has_value());
  EXPECT_EQ(d.camera_index().size(), 10U);
  EXPECT_EQ(d.camera_index().front().time, from_nanoseconds(1403715273262142976));
  EXPECT_THAT(d.notes(), ::testing::Contains(HasSubstr("no imu0/data.csv: no IMU")));
  EXPECT_EQ(d.load_camera_frame(9).height, 480);
}

TEST(Dataset, LayoutNames) {
  EXPECT_STREQ(to_string(DatasetLayout::kitti_odometry), "kitti-odometry");
  EXPECT_STREQ(to_string(DatasetLayout::pcd_folder), "pcd-folder");
}

}  // namespace
}  // namespace fednav::io
