#include <fednav/cloud/voxel_grid.hpp>
#include <fednav/core/error.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>

namespace fednav::cloud {
namespace {

struct VoxelHash {
  std::size_t operator()(const Eigen::Vector3i& v) const noexcept {
    // Three large primes (Teschner et al. 2003), the usual spatial hash.
    return static_cast<std::size_t>(static_cast<std::uint32_t>(v.x()) * 73856093u ^
                                    static_cast<std::uint32_t>(v.y()) * 19349663u ^
                                    static_cast<std::uint32_t>(v.z()) * 83492791u);
  }
};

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
  std::unordered_map<Eigen::Vector3i, std::size_t, VoxelHash> slot_of;
  slot_of.reserve(cloud.size() / 2 + 1);
  std::vector<Accumulator> acc;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    if (!p.allFinite()) continue;
    const auto [it, inserted] = slot_of.try_emplace(voxel_of(p, voxel_size), acc.size());
    if (inserted) {
      acc.emplace_back();
      if (cloud.has_ring()) acc.back().ring = cloud.rings[i];
    }
    Accumulator& a = acc[it->second];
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

}  // namespace fednav::cloud
