#pragma once
/// @file
/// The point cloud of fednav: positions plus optional per-point attributes, on Eigen.

#include <fednav/core/se3.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace fednav::cloud {

/// Points in one frame (metres). Each attribute vector is either empty (absent) or has one entry per
/// point; `check_consistent()` enforces that.
struct PointCloud {
  std::vector<Eigen::Vector3d> points;  ///< m
  std::vector<float> intensities;       ///< sensor intensity / reflectance, optional
  std::vector<std::uint16_t> rings;     ///< beam index, optional
  std::vector<float> times;             ///< s after the sweep's start, optional

  [[nodiscard]] std::size_t size() const { return points.size(); }
  [[nodiscard]] bool empty() const { return points.empty(); }
  [[nodiscard]] bool has_intensity() const { return !intensities.empty(); }
  [[nodiscard]] bool has_ring() const { return !rings.empty(); }
  [[nodiscard]] bool has_time() const { return !times.empty(); }

  /// Throws fednav::Error naming `source` when an attribute's size differs from the point count.
  void check_consistent(const std::string& source) const;
};

/// The cloud with every point mapped by T (p' = T p); attributes are kept.
[[nodiscard]] PointCloud transformed(const PointCloud& cloud, const SE3& T);

/// Points i of `indices`, with their attributes.
[[nodiscard]] PointCloud select(const PointCloud& cloud, const std::vector<std::size_t>& indices);

}  // namespace fednav::cloud
