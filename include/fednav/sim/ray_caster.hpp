#pragma once
/// @file
/// Ray casting against a World, behind a small interface so that the ray-tracing library (Embree)
/// stays inside one .cpp file.

#include <fednav/sim/world.hpp>

#include <Eigen/Core>

#include <memory>
#include <optional>

namespace fednav::sim {

/// The first surface a ray meets.
struct RayHit {
  double distance = 0.0;                              ///< m along the (unit) direction
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< the face's outward normal
  int face = -1;                                      ///< index into World::faces
  int material = -1;                                  ///< index into World::materials
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();       ///< texture coordinates on the face, m
};

/// Finds the first intersection of rays with a world. Thread-safe for concurrent queries.
class RayCaster {
 public:
  virtual ~RayCaster() = default;
  /// The nearest hit along origin + s·direction for s in (0, max_range]; `direction` must be unit.
  [[nodiscard]] virtual std::optional<RayHit> intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                                        double max_range) const = 0;
};

/// A caster over the world's triangles using Embree 3 (BVH, single-ray queries). The world must
/// outlive the caster. Throws fednav::Error when the world has no triangles.
[[nodiscard]] std::unique_ptr<RayCaster> make_ray_caster(const World& world);

}  // namespace fednav::sim
