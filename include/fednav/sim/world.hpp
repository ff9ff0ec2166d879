#pragma once
/// @file
/// An indoor world: planar faces with materials, triangulated for ray casting. Built from
/// primitives (walls, boxes, desks, cylinders) by the functions below or from YAML
/// (sim/world_yaml.hpp). World frame: ENU-like, x east, y north, z up, metres; the floor is z = 0.

#include <fednav/sim/mesh_io.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fednav::sim {

/// How a material's surface is patterned (procedural, deterministic per seed: sim/texture.hpp).
enum class TextureKind { plain, poster, wood, carpet, brick, concrete };

/// A surface material.
struct Material {
  std::string name;
  TextureKind texture = TextureKind::plain;
  double albedo = 0.8;        ///< mean grey reflectance seen by the camera, 0..1
  double reflectivity = 0.5;  ///< LiDAR reflectivity at normal incidence, 0..1 (intensity)
  /// A glass pane: most LiDAR beams pass through it (LidarModelConfig::glass_return); the camera
  /// sees it as an opaque faint pane of its albedo (no refraction or see-through rendering).
  bool glass = false;
};

/// A planar convex face: the plane n·x = offset, texture axes in metres, a material.
struct Face {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, pointing out of the solid
  double offset = 0.0;                                ///< n·x on the plane
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();   ///< texture origin on the plane
  Eigen::Vector3d u_axis = Eigen::Vector3d::UnitX();  ///< unit texture axes in the plane
  Eigen::Vector3d v_axis = Eigen::Vector3d::UnitY();
  int material = 0;
  /// Texture coordinates (m) of a point on the plane.
  [[nodiscard]] Eigen::Vector2d uv(const Eigen::Vector3d& p) const {
    return {(p - origin).dot(u_axis), (p - origin).dot(v_axis)};
  }
};

/// A top-down outline of an obstacle, for maps and path checks (metres, world x-y).
struct Footprint {
  std::vector<Eigen::Vector2d> corners;  ///< convex polygon, counter-clockwise
  double z_min = 0.0, z_max = 0.0;
  int material = 0;
};

/// The world: materials, faces, their triangles and the floor rectangle.
struct World {
  std::string name;
  Eigen::Vector2d floor_min = Eigen::Vector2d::Zero();  ///< m
  Eigen::Vector2d floor_max = Eigen::Vector2d::Zero();  ///< m
  double ceiling_height = 3.0;                          ///< m
  std::vector<Material> materials;
  std::vector<Face> faces;
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<int> triangle_face;  ///< face of each triangle
  std::vector<Footprint> footprints;

  /// Index of a material by name; -1 when unknown.
  [[nodiscard]] int material_index(const std::string& name) const;
};

/// Adds a convex planar polygon (corners counter-clockwise seen from the side its normal points
/// to) as one face; returns the face index.
int add_polygon(World& world, const std::vector<Eigen::Vector3d>& corners, int material);
/// A box: centre (m), full size (m), rotation about z (rad); the 6 faces point outwards.
void add_box(World& world, const Eigen::Vector3d& center, const Eigen::Vector3d& size, double yaw, int material);
/// A vertical wall from (x,y) `from` to `to`, `thickness` across, from z = z0 to z0 + height.
void add_wall(World& world, const Eigen::Vector2d& from, const Eigen::Vector2d& to, double thickness, double z0,
              double height, int material);
/// A vertical cylinder (a prism of `segments` facets) standing on z = z0.
void add_cylinder(World& world, const Eigen::Vector2d& center, double radius, double z0, double height, int material,
                  int segments = 24);
/// A desk: a 4 cm top at `height` over two side panels.
void add_desk(World& world, const Eigen::Vector2d& center, const Eigen::Vector2d& size, double height, double yaw,
              int material);
/// Every triangle of a mesh, already placed in the world frame, as a face of its own (normals by
/// the right-hand rule of the corner order). Throws fednav::Error for a degenerate triangle.
void add_mesh(World& world, const TriangleMesh& mesh, int material);
/// The floor (z = 0, facing up) and ceiling (facing down) over the floor rectangle.
void add_floor_and_ceiling(World& world, int floor_material, int ceiling_material);

}  // namespace fednav::sim
