#include <fednav/core/error.hpp>
#include <fednav/io/cloud_io.hpp>

#include "support/test_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace fednav::io {
namespace {

cloud::PointCloud sample_cloud() {
  cloud::PointCloud c;
  for (int i = 0; i < 50; ++i) {
    c.points.emplace_back(0.25 * i, -0.5 * i, 1.0 + 0.125 * i);
    c.intensities.push_back(static_cast<float>(i) * 0.5f);
    c.rings.push_back(static_cast<std::uint16_t>(i % 16));
    c.times.push_back(static_cast<float>(i) * 1e-3f);
  }
  return c;
}

void expect_same(const cloud::PointCloud& a, const cloud::PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR((a.points[i] - b.points[i]).norm(), 0.0, 1e-5);
    EXPECT_EQ(a.intensities[i], b.intensities[i]);
    EXPECT_EQ(a.rings[i], b.rings[i]);
    EXPECT_EQ(a.times[i], b.times[i]);
  }
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CloudIo, RoundTripEveryWritableFormat) {
  const std::string dir = test::scratch_dir("cloud_io_roundtrip");
  const cloud::PointCloud c = sample_cloud();
  for (const char* name : {"c.pcd", "c.ply", "c.bin"}) {
    const std::string path = dir + "/" + name;
    write_cloud(path, c);
    const CloudReadResult r = read_cloud_file(path);
    SCOPED_TRACE(name);
    expect_same(c, r.cloud);
    EXPECT_EQ(r.dropped_non_finite, 0u);
  }
  EXPECT_NE(read_bytes(dir + "/c.pcd").find("DATA binary\n"), std::string::npos);
  EXPECT_EQ(read_cloud_file(dir + "/c.bin").format, CloudFormat::fednav_bin);
}

TEST(CloudIo, KittiBinIsDetectedAndReflectanceBecomesIntensity) {
  const std::string dir = test::scratch_dir("cloud_io_kitti");
  std::string bytes;
  const float values[] = {1.f, 2.f, 3.f, 0.25f, -1.f, 5.f, 0.5f, 0.75f, 7.f, 8.f, 9.f, 0.1f};  // 3 points: 48 bytes
  bytes.append(reinterpret_cast<const char*>(values), sizeof values);
  test::write_bytes(dir + "/000000.bin", bytes);  // 48 bytes: a multiple of 16 and 24; rings 0.5 are implausible
  const CloudReadResult r = read_cloud_file(dir + "/000000.bin");
  EXPECT_EQ(r.format, CloudFormat::kitti_bin);
  ASSERT_EQ(r.cloud.size(), 3u);
  EXPECT_FLOAT_EQ(r.cloud.intensities[1], 0.75f);
  EXPECT_DOUBLE_EQ(r.cloud.points[2].z(), 9.0);
}

TEST(CloudIo, AsciiPcdAndPlyWithNanPointsDropThemWithACount) {
  const std::string dir = test::scratch_dir("cloud_io_ascii");
  test::write_bytes(
      dir + "/a.pcd",
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity ring\nSIZE 4 4 4 4 2\nTYPE F F F F U\nCOUNT 1 1 1 1 1\n"
      "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n1 2 3 0.5 7\nnan nan nan 0 0\n4 5 6 1 9\n");
  const CloudReadResult r = read_cloud_file(dir + "/a.pcd");
  ASSERT_EQ(r.cloud.size(), 2u);
  EXPECT_EQ(r.dropped_non_finite, 1u);
  EXPECT_EQ(r.cloud.rings[1], 9);
  EXPECT_DOUBLE_EQ(r.cloud.points[1].y(), 5.0);

  test::write_bytes(
      dir + "/a.ply",
      "ply\nformat ascii 1.0\ncomment x\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar ring\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "1 2 3 4\n5 6 7 8\n3 0 1 1\n");
  const cloud::PointCloud p = read_cloud(dir + "/a.ply");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.rings[1], 8);
  EXPECT_FALSE(p.has_intensity());
}

TEST(CloudIo, BadFilesThrowFileErrorNamingTheFile) {
  const std::string dir = test::scratch_dir("cloud_io_bad");
  const auto expect_file_error = [](const std::string& path) {
    try {
      (void)read_cloud(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const FileError& e) {
      EXPECT_EQ(e.path(), path);
    }
  };
  expect_file_error(dir + "/missing.pcd");
  test::write_bytes(dir + "/empty.pcd", "");
  expect_file_error(dir + "/empty.pcd");
  test::write_bytes(dir + "/empty.bin", "");
  expect_file_error(dir + "/empty.bin");
  test::write_bytes(dir + "/odd.bin", std::string(25, '\0'));
  expect_file_error(dir + "/odd.bin");
  test::write_bytes(dir + "/x.xyz", "1 2 3\n");
  expect_file_error(dir + "/x.xyz");
  test::write_bytes(dir + "/junk.pcd", "hello world\n");
  expect_file_error(dir + "/junk.pcd");
  test::write_bytes(dir + "/junk.ply", "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nend_header\n1\n");
  expect_file_error(dir + "/junk.ply");
  const float nan = std::nanf("");
  const float all_nan[] = {nan, nan, nan, 0.f, 0.f, 0.f};
  test::write_bytes(dir + "/nan.bin", std::string(reinterpret_cast<const char*>(all_nan), sizeof all_nan));
  expect_file_error(dir + "/nan.bin");
  // A binary PCD cut in the middle of its data.
  write_cloud(dir + "/whole.pcd", sample_cloud());
  const std::string whole = read_bytes(dir + "/whole.pcd");
  const std::size_t data_at = whole.find("DATA binary\n") + 12;  // PCL pads the file after the data
  test::write_bytes(dir + "/cut.pcd", whole.substr(0, data_at + 500));
  expect_file_error(dir + "/cut.pcd");
  // No points at all is an error on reading (a detector cannot use it) but a valid file to write.
  write_cloud(dir + "/none.pcd", cloud::PointCloud{});
  expect_file_error(dir + "/none.pcd");
}

// Element counts the bytes cannot hold are refused before the parser loops over them (a fuzzer
// input with 10^15 property-less "face" records before the vertices ran for minutes), and binary
// records without properties are skipped: they take no bytes.
TEST(CloudIo, PlyElementCountsAreBoundedByTheBytesLeft) {
  const std::string vertices = "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  const std::string huge = "element face 999999999999999\n";
  EXPECT_THROW((void)parse_ply("ply\nformat ascii 1.0\n" + huge + vertices + "1 2 3\n", "a.ply"), FileError);
  EXPECT_THROW((void)parse_ply("ply\nformat ascii 1.0\n" + huge + "property uchar n\n" + vertices + "1 2 3\n", "b.ply"),
               FileError);
  const float xyz[] = {1.f, 2.f, 3.f};
  const std::string one(reinterpret_cast<const char*>(xyz), sizeof xyz);
  const cloud::PointCloud c = parse_ply("ply\nformat binary_little_endian 1.0\n" + huge + vertices + one, "c.ply");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.points[0].z(), 3.0);
  EXPECT_THROW(
      (void)parse_ply("ply\nformat binary_little_endian 1.0\n" + huge + "property uchar n\n" + vertices + one, "d.ply"),
      FileError);
}

TEST(CloudIo, RealSixteenLineScanWithUint8Ring) {
  FEDNAV_REQUIRE_SHARED_DATA("lidar/sad_16line_ring/first.pcd");
  const CloudReadResult r = read_cloud_file(test::shared_data("lidar/sad_16line_ring/first.pcd"));
  EXPECT_EQ(r.cloud.size() + r.dropped_non_finite, 24475u);
  ASSERT_TRUE(r.cloud.has_ring());
  ASSERT_TRUE(r.cloud.has_intensity());
  std::uint16_t max_ring = 0;
  for (auto ring : r.cloud.rings) max_ring = std::max(max_ring, ring);
  EXPECT_EQ(max_ring, 15);
}

TEST(CloudIo, RealBinaryCompressedRoomScan) {
  FEDNAV_REQUIRE_SHARED_DATA("lidar/pcl_room_scan_pair/room_scan1.pcd");
  const CloudReadResult r = read_cloud_file(test::shared_data("lidar/pcl_room_scan_pair/room_scan1.pcd"));
  EXPECT_EQ(r.cloud.size() + r.dropped_non_finite, 112586u);
  double max_range = 0;
  for (const auto& p : r.cloud.points) max_range = std::max(max_range, p.norm());
  EXPECT_GT(max_range, 5.0);
  EXPECT_LT(max_range, 40.0);
}

}  // namespace
}  // namespace fednav::io
