// PCD files written through PCL's io (the only file that includes PCL headers in the io module).
// Reading is our own code (pcd_read.cpp): PCL's readers crash on malformed files.
#include <fednav/core/error.hpp>
#include <fednav/io/cloud_io.hpp>

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/exceptions.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

namespace fednav::io {

void write_pcd(const std::string& path, const cloud::PointCloud& cloud) {
  cloud.check_consistent(path);
  pcl::PCLPointCloud2 c;
  std::uint32_t offset = 0;
  const auto add = [&](const char* name, std::uint8_t datatype, std::uint32_t size) {
    pcl::PCLPointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = datatype;
    f.count = 1;
    c.fields.push_back(f);
    offset += size;
  };
  add("x", pcl::PCLPointField::FLOAT32, 4);
  add("y", pcl::PCLPointField::FLOAT32, 4);
  add("z", pcl::PCLPointField::FLOAT32, 4);
  const std::uint32_t intensity_at = offset;
  if (cloud.has_intensity()) add("intensity", pcl::PCLPointField::FLOAT32, 4);
  const std::uint32_t ring_at = offset;
  if (cloud.has_ring()) add("ring", pcl::PCLPointField::UINT16, 2);
  const std::uint32_t time_at = offset;
  if (cloud.has_time()) add("t", pcl::PCLPointField::FLOAT32, 4);
  c.point_step = offset;
  c.width = static_cast<std::uint32_t>(cloud.size());
  c.height = 1;
  c.row_step = c.point_step * c.width;
  c.is_dense = true;
  c.data.resize(static_cast<std::size_t>(c.row_step));
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::uint8_t* rec = c.data.data() + i * c.point_step;
    for (int a = 0; a < 3; ++a) {
      const float v = static_cast<float>(cloud.points[i][a]);
      c.is_dense = c.is_dense && std::isfinite(v);
      std::memcpy(rec + 4 * a, &v, 4);
    }
    if (cloud.has_intensity()) std::memcpy(rec + intensity_at, &cloud.intensities[i], 4);
    if (cloud.has_ring()) std::memcpy(rec + ring_at, &cloud.rings[i], 2);
    if (cloud.has_time()) std::memcpy(rec + time_at, &cloud.times[i], 4);
  }
  if (cloud.empty()) {
    // PCL refuses to write an empty cloud; an empty result (no keypoints) is still a valid file.
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw FileError(path, "cannot open file for writing");
    out << pcl::PCDWriter().generateHeaderBinary(c, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity());
    if (!out) throw FileError(path, "write error");
    return;
  }
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  try {
    if (pcl::io::savePCDFile(path, c, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), true) < 0) {
      throw FileError(path, "cannot write PCD file");
    }
  } catch (const pcl::PCLException& e) {
    throw FileError(path, std::string("cannot write PCD file: ") + e.what());
  }
}

}  // namespace fednav::io
