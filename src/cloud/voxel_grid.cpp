#include <fednav/cloud/voxel_grid.hpp>
#include <fednav/cloud/voxel_index.hpp>
#include <fednav/core/error.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace fednav::cloud {
namespace {

struct Accumulator {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double intensity = 0.0;
  double time = 0.0;
  std::uint16_t ring = 0;
  std::size_t count = 0;
};

}  // namespace

Eigen::Vector3i voxel_of(const Eigen::Vector3d& p, double voxel_size) {
  constexpr double limit = static_cast<double>(std::numeric_limits<int>::max());
  Eigen::Vector3i out;
  for (int a = 0; a < 3; ++a) {
    const double c = std::floor(p[a] / voxel_size);
    if (!std::isfinite(c) || c >= limit || c <= -limit) {
      throw Error("voxel grid: point coordinate " + std::to_string(p[a]) + " m is out of range for voxel size " +
                  std::to_string(voxel_size) + " m");
    }
    out[a] = static_cast<int>(c);
  }
  return out;
}

PointCloud voxel_downsample(const PointCloud& cloud, double voxel_size) {
  if (!(voxel_size > 0.0) || !std::isfinite(voxel_size)) {
    throw Error("voxel_downsample: voxel size must be positive and finite, got " + std::to_string(voxel_size));
  }
  cloud.check_consistent("voxel_downsample");
  VoxelIndex index;
  index.reserve(cloud.size() / 2 + 1);
  std::vector<Accumulator> acc;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    if (!p.allFinite()) continue;
    const auto next = static_cast<std::uint32_t>(acc.size());
    const std::uint32_t slot = index.insert(voxel_of(p, voxel_size), next);
    if (slot == next) {
      acc.emplace_back();
      if (cloud.has_ring()) acc.back().ring = cloud.rings[i];
    }
    Accumulator& a = acc[slot];
    a.sum += p;
    if (cloud.has_intensity()) a.intensity += cloud.intensities[i];
    if (cloud.has_time()) a.time += cloud.times[i];
    ++a.count;
  }
  PointCloud out;
  out.points.reserve(acc.size());
  for (const Accumulator& a : acc) out.points.push_back(a.sum / static_cast<double>(a.count));
  if (cloud.has_intensity()) {
    for (const Accumulator& a : acc)
      out.intensities.push_back(static_cast<float>(a.intensity / static_cast<double>(a.count)));
  }
  if (cloud.has_time()) {
    for (const Accumulator& a : acc) out.times.push_back(static_cast<float>(a.time / static_cast<double>(a.count)));
  }
  if (cloud.has_ring()) {
    for (const Accumulator& a : acc) out.rings.push_back(a.ring);
  }
  return out;
}

std::vector<Eigen::Vector3d> voxel_subsample(const std::vector<Eigen::Vector3d>& points, double voxel_size) {
  if (!(voxel_size > 0.0) || !std::isfinite(voxel_size)) {
    throw Error("voxel_subsample: voxel_size must be a positive finite number, got " + std::to_string(voxel_size));
  }
  VoxelIndex index;
  index.reserve(points.size());
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) continue;
    const auto next = static_cast<std::uint32_t>(out.size());
    if (index.insert(voxel_of(p, voxel_size), next) == next) out.push_back(p);
  }
  return out;
}

}  // namespace fednav::cloud
