// Our PCD reader (io) against PCL's pcl::io::loadPCDFile on the real scans and on files PCL writes
// in every DATA kind: same points, bit for bit, NaN points included.
#include <fednav/io/cloud_io.hpp>

#include "support/test_data.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace fednav::features {
namespace {

/// Exact equality of floats, NaN equal to NaN.
bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

/// Value of field `name` of point `i` of a PCL blob, of whatever type the file has; NaN when absent.
double pcl_value(const pcl::PCLPointCloud2& c, const char* name, std::size_t i) {
  for (const auto& f : c.fields) {
    if (f.name != name) continue;
    const std::uint8_t* p = c.data.data() + i * c.point_step + f.offset;
    const auto load = [p](auto v) {
      std::memcpy(&v, p, sizeof v);
      return static_cast<double>(v);
    };
    switch (f.datatype) {
      case pcl::PCLPointField::INT8:
        return load(std::int8_t{});
      case pcl::PCLPointField::UINT8:
        return load(std::uint8_t{});
      case pcl::PCLPointField::INT16:
        return load(std::int16_t{});
      case pcl::PCLPointField::UINT16:
        return load(std::uint16_t{});
      case pcl::PCLPointField::INT32:
        return load(std::int32_t{});
      case pcl::PCLPointField::UINT32:
        return load(std::uint32_t{});
      case pcl::PCLPointField::FLOAT32:
        return load(float{});
      default:
        return load(double{});
    }
  }
  return std::nan("");
}

void expect_same_as_pcl(const std::string& path, bool with_intensity) {
  SCOPED_TRACE(path);
  const cloud::PointCloud ours = io::read_pcd(path);
  pcl::PCLPointCloud2 theirs;
  ASSERT_EQ(pcl::io::loadPCDFile(path, theirs), 0);
  ASSERT_EQ(ours.size(), static_cast<std::size_t>(theirs.width) * theirs.height);
  ASSERT_EQ(ours.has_intensity(), with_intensity);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    const bool ok = same(ours.points[i].x(), pcl_value(theirs, "x", i)) &&
                    same(ours.points[i].y(), pcl_value(theirs, "y", i)) &&
                    same(ours.points[i].z(), pcl_value(theirs, "z", i)) &&
                    (!with_intensity || same(ours.intensities[i], pcl_value(theirs, "intensity", i)));
    differ += ok ? 0 : 1;
  }
  EXPECT_EQ(differ, 0u);
}

TEST(PcdReaderAgainstPcl, RealScansBinaryAndBinaryCompressed) {
  for (const char* rel : {"lidar/sad_16line_ring/first.pcd", "lidar/pcl_room_scan_pair/room_scan1.pcd",
                          "lidar/kitti_raw_udacity_data_1/0000000000.pcd"}) {
    FEDNAV_REQUIRE_SHARED_DATA(rel);
    expect_same_as_pcl(test::shared_data(rel), std::string(rel).find("room") == std::string::npos);
  }
}

TEST(PcdReaderAgainstPcl, EveryDataKindPclWrites) {
  const std::string dir = test::scratch_dir("pcd_reader_pcl");
  pcl::PointCloud<pcl::PointXYZINormal> c;  // padded records with extra fields around x y z intensity
  std::mt19937 rng(7);
  std::normal_distribution<float> g(0.f, 20.f);
  for (int i = 0; i < 3000; ++i) {
    pcl::PointXYZINormal p;
    p.x = g(rng);
    p.y = g(rng);
    p.z = i % 97 == 0 ? std::nanf("") : g(rng);
    p.intensity = static_cast<float>(i % 256);
    p.normal_x = p.normal_y = 0.f;
    p.normal_z = 1.f;
    p.curvature = 0.01f * static_cast<float>(i % 13);
    c.push_back(p);
  }
  c.is_dense = false;
  // Repetitive data exercises LZF's long back references.
  for (int i = 0; i < 2000; ++i) c.push_back(c.points[static_cast<std::size_t>(i % 5)]);
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir + "/b.pcd", c), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(dir + "/c.pcd", c), 0);
  ASSERT_EQ(pcl::io::savePCDFileASCII(dir + "/a.pcd", c), 0);
  expect_same_as_pcl(dir + "/b.pcd", true);
  expect_same_as_pcl(dir + "/c.pcd", true);
  expect_same_as_pcl(dir + "/a.pcd", true);
}

}  // namespace
}  // namespace fednav::features
