// Folders of PCD scans with a times file: the real MulRan keyframes and a written-then-read folder.
#include <fednav/core/error.hpp>
#include <fednav/io/cloud_io.hpp>
#include <fednav/io/dataset.hpp>

#include "io/dataset_folder_support.hpp"
#include "support/test_data.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

namespace fs = std::filesystem;

namespace fednav::io {
namespace {

using test_support::write_text;
using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(PcdFolder, ReadsTheRealMulranKeyframes) {
  FEDNAV_REQUIRE_SHARED_DATA("lidar/mulran_riverside02_keyframes/times.txt");
  const Dataset d = Dataset::open(test::shared_data("lidar/mulran_riverside02_keyframes"));
  EXPECT_EQ(d.layout(), DatasetLayout::pcd_folder);
  EXPECT_EQ(d.lidar_format(), ScanFormat::pcd);
  ASSERT_EQ(d.lidar_index().size(), 100U);
  EXPECT_EQ(d.lidar_index().front().time, 1565943695.2280283);
  EXPECT_EQ(d.lidar_index().back().time, 1565943806.5337226);
  // optimized_poses.txt is the ground truth; its first row's translation is (-0.00824249, -0.0142656, -0.0215974).
  ASSERT_EQ(d.groundtruth().size(), 100U);
  EXPECT_EQ(d.groundtruth().front().T_world_body.translation(), Eigen::Vector3d(-0.00824249, -0.0142656, -0.0215974));
  EXPECT_EQ(d.groundtruth()[1].T_world_body.translation(), Eigen::Vector3d(-1.9494, -0.0144169, 0.0611163));
  EXPECT_THAT(d.notes(), ::testing::Contains(HasSubstr("odom_poses.txt: an odometry estimate")));
  const LidarScan first = d.load_lidar_scan(0);
  EXPECT_EQ(first.points.size(), 12999U);
  EXPECT_EQ(d.load_lidar_scan(99).points.size(), 13583U);
  ASSERT_TRUE(d.sensors().lidar.has_value());
  EXPECT_LT((d.sensors().lidar->T_body_sensor.matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-15);
}

fs::path write_folder(const std::string& name) {
  const fs::path dir = test::scratch_dir(name);
  cloud::PointCloud a;
  a.points = {{1.0, 2.0, 3.0}, {-0.5, 0.25, 4.0}};
  a.intensities = {0.5F, 0.75F};
  a.rings = {3, 7};
  a.times = {0.0F, 0.05F};
  fs::create_directories(dir / "scans");
  write_cloud((dir / "scans" / "000000.pcd").string(), a);
  a.points[0].x() = 9.0;
  write_cloud((dir / "scans" / "000001.pcd").string(), a);
  write_text(dir / "times.txt", "100.5\n101.25\n");
  write_text(dir / "optimized_poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 2 0 1 0 0 0 0 1 0\n");
  return dir;
}

TEST(PcdFolder, RoundTripExactValues) {
  const Dataset d = Dataset::open(write_folder("pcd_folder_rt").string());
  ASSERT_EQ(d.lidar_index().size(), 2U);
  EXPECT_EQ(d.lidar_index()[1].time, 101.25);
  const LidarScan s = d.load_lidar_scan(1);
  EXPECT_EQ(s.time, 101.25);
  ASSERT_EQ(s.points.size(), 2U);
  EXPECT_EQ(s.points[0].x, 9.0F);
  EXPECT_EQ(s.points[1].y, 0.25F);
  EXPECT_EQ(s.points[1].intensity, 0.75F);
  EXPECT_EQ(s.points[1].ring, 7);
  EXPECT_EQ(s.points[1].time_offset, 0.05F);
  ASSERT_EQ(d.groundtruth().size(), 2U);
  EXPECT_EQ(d.groundtruth()[1].T_world_body.translation(), Eigen::Vector3d(2, 0, 0));
  EXPECT_EQ(d.groundtruth()[1].time, 101.25);
}

TEST(PcdFolder, BadInputIsAnErrorNamingTheFile) {
  fs::path dir = write_folder("pcd_folder_count");
  write_text(dir / "times.txt", "100.5\n101.25\n102\n");
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<FileError>(
                  AllOf(HasSubstr((dir / "times.txt").string()), HasSubstr("has 3 times but"))));
  dir = write_folder("pcd_folder_poses");
  write_text(dir / "optimized_poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n");
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<FileError>(HasSubstr((dir / "optimized_poses.txt").string())));
  dir = write_folder("pcd_folder_backwards");
  write_text(dir / "times.txt", "100.5\n100.5\n");
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<ParseError>(HasSubstr((dir / "times.txt").string() + ":2")));
}

}  // namespace
}  // namespace fednav::io
