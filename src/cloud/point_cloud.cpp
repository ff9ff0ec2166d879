#include <fednav/cloud/point_cloud.hpp>
#include <fednav/core/error.hpp>

namespace fednav::cloud {

void PointCloud::check_consistent(const std::string& source) const {
  const auto check = [&](std::size_t n, const char* name) {
    if (n != 0 && n != points.size()) {
      throw Error(source + ": " + name + " has " + std::to_string(n) + " entries for " + std::to_string(points.size()) +
                  " points");
    }
  };
  check(intensities.size(), "intensity");
  check(rings.size(), "ring");
  check(times.size(), "time");
}

PointCloud transformed(const PointCloud& cloud, const SE3& T) {
  PointCloud out = cloud;
  const Eigen::Matrix3d R = T.rotation().matrix();
  const Eigen::Vector3d& t = T.translation();
  for (Eigen::Vector3d& p : out.points) p = R * p + t;
  return out;
}

PointCloud select(const PointCloud& cloud, const std::vector<std::size_t>& indices) {
  PointCloud out;
  out.points.reserve(indices.size());
  for (std::size_t i : indices) out.points.push_back(cloud.points[i]);
  if (cloud.has_intensity()) {
    for (std::size_t i : indices) out.intensities.push_back(cloud.intensities[i]);
  }
  if (cloud.has_ring()) {
    for (std::size_t i : indices) out.rings.push_back(cloud.rings[i]);
  }
  if (cloud.has_time()) {
    for (std::size_t i : indices) out.times.push_back(cloud.times[i]);
  }
  return out;
}

}  // namespace fednav::cloud
