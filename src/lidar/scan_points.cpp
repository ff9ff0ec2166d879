#include <fednav/lidar/scan_points.hpp>

#include "lidar/voxel_index.hpp"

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

std::vector<Eigen::Vector3d> voxel_subsample(const std::vector<Eigen::Vector3d>& points, double voxel_size) {
  if (!(voxel_size > 0.0) || !std::isfinite(voxel_size)) {
    throw Error("voxel_subsample: voxel_size must be a positive finite number, got " + std::to_string(voxel_size));
  }
  const double inv = 1.0 / voxel_size;
  detail::VoxelIndex index;
  index.reserve(points.size());
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) continue;
    const auto next = static_cast<std::uint32_t>(out.size());
    if (index.insert(detail::voxel_key(p, inv), next) == next) out.push_back(p);
  }
  return out;
}

}  // namespace fednav::lidar
