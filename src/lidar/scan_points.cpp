#include <fednav/lidar/scan_points.hpp>

#include <fednav/core/error.hpp>

#include <cmath>
#include <string>

namespace fednav::lidar {

TimedPoints scan_points(const LidarScan& scan, double min_range, double max_range) {
  if (!(min_range <= max_range)) {
    throw Error("scan_points: min_range " + std::to_string(min_range) + " exceeds max_range " +
                std::to_string(max_range));
  }
  TimedPoints out;
  out.points.reserve(scan.points.size());
  out.times.reserve(scan.points.size());
  const double min_sq = min_range * min_range;
  const double max_sq = max_range * max_range;
  for (const LidarPoint& q : scan.points) {
    const Eigen::Vector3d p(q.x, q.y, q.z);
    const double r2 = p.squaredNorm();
    if (!std::isfinite(r2) || !std::isfinite(q.time_offset) || r2 < min_sq || r2 > max_sq) continue;
    out.points.push_back(p);
    out.times.push_back(q.time_offset);
  }
  return out;
}

std::vector<Eigen::Vector3d> transformed(const std::vector<Eigen::Vector3d>& points, const SE3& T) {
  std::vector<Eigen::Vector3d> out(points.size());
  const Eigen::Matrix3d R = T.rotation().matrix();
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = R * points[i] + T.translation();
  return out;
}

}  // namespace fednav::lidar
