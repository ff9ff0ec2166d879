#include <fednav/core/error.hpp>
#include <fednav/sim/world.hpp>

#include <cmath>
#include <numbers>

namespace fednav::sim {
namespace {

Eigen::Vector3d up() { return Eigen::Vector3d::UnitZ(); }

// Texture axes for a plane: vertical faces use (horizontal, up), horizontal faces use (x, y).
void set_texture_axes(Face& face, const Eigen::Vector3d& origin) {
  face.origin = origin;
  if (std::abs(face.normal.z()) > 0.9) {
    face.u_axis = Eigen::Vector3d::UnitX();
    face.v_axis = face.normal.z() > 0 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d(0, -1, 0);
  } else {
    face.u_axis = up().cross(face.normal).normalized();  // left to right seen from outside
    face.v_axis = face.normal.cross(face.u_axis).normalized();
  }
}

std::vector<Eigen::Vector2d> rectangle(const Eigen::Vector2d& center, const Eigen::Vector2d& half, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  std::vector<Eigen::Vector2d> corners;
  for (const auto& d :
       {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1)}) {
    const Eigen::Vector2d local(d.x() * half.x(), d.y() * half.y());
    corners.push_back(center + Eigen::Vector2d(c * local.x() - s * local.y(), s * local.x() + c * local.y()));
  }
  return corners;
}

// A vertical prism over a convex counter-clockwise footprint, from z0 to z1.
void add_prism(World& world, const std::vector<Eigen::Vector2d>& footprint, double z0, double z1, int material) {
  const std::size_t n = footprint.size();
  std::vector<Eigen::Vector3d> bottom, top;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = footprint[i];
    const Eigen::Vector2d& b = footprint[(i + 1) % n];
    add_polygon(world, {{a.x(), a.y(), z0}, {b.x(), b.y(), z0}, {b.x(), b.y(), z1}, {a.x(), a.y(), z1}}, material);
    top.emplace_back(a.x(), a.y(), z1);
    bottom.emplace_back(footprint[n - 1 - i].x(), footprint[n - 1 - i].y(), z0);
  }
  // Faces flush with the floor or the ceiling are never seen and would only compete with them.
  if (z1 < world.ceiling_height - 1e-9) add_polygon(world, top, material);
  if (z0 > 1e-9) add_polygon(world, bottom, material);
  world.footprints.push_back({footprint, z0, z1, material});
}

}  // namespace

int World::material_index(const std::string& material_name) const {
  for (std::size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == material_name) return static_cast<int>(i);
  }
  return -1;
}

int add_polygon(World& world, const std::vector<Eigen::Vector3d>& corners, int material) {
  if (corners.size() < 3) throw Error("world '" + world.name + "': a face needs at least 3 corners");
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // Newell's method: robust for any planar polygon
  for (std::size_t i = 0; i < corners.size(); ++i) normal += corners[i].cross(corners[(i + 1) % corners.size()]);
  if (normal.norm() < 1e-12) throw Error("world '" + world.name + "': degenerate (zero-area) face");
  Face face;
  face.normal = normal.normalized();
  face.offset = face.normal.dot(corners[0]);
  face.material = material;
  set_texture_axes(face, corners[0]);
  const int index = static_cast<int>(world.faces.size());
  world.faces.push_back(face);
  const auto first = static_cast<std::uint32_t>(world.vertices.size());
  for (const auto& c : corners) world.vertices.push_back(c.cast<float>());
  for (std::uint32_t i = 1; i + 1 < corners.size(); ++i) {
    world.triangles.push_back({first, first + i, first + i + 1});
    world.triangle_face.push_back(index);
  }
  return index;
}

void add_box(World& world, const Eigen::Vector3d& center, const Eigen::Vector3d& size, double yaw, int material) {
  if (size.minCoeff() <= 0.0) throw Error("world '" + world.name + "': a box needs a positive size");
  add_prism(world, rectangle(center.head<2>(), size.head<2>() / 2, yaw), center.z() - size.z() / 2,
            center.z() + size.z() / 2, material);
}

void add_wall(World& world, const Eigen::Vector2d& from, const Eigen::Vector2d& to, double thickness, double z0,
              double height, int material) {
  const Eigen::Vector2d d = to - from;
  if (d.norm() < 1e-6 || thickness <= 0.0 || height <= 0.0) {
    throw Error("world '" + world.name + "': a wall needs a positive length, thickness and height");
  }
  const double yaw = std::atan2(d.y(), d.x());
  add_prism(world, rectangle((from + to) / 2, {d.norm() / 2, thickness / 2}, yaw), z0, z0 + height, material);
}

void add_cylinder(World& world, const Eigen::Vector2d& center, double radius, double z0, double height, int material,
                  int segments) {
  if (radius <= 0.0 || height <= 0.0 || segments < 3) throw Error("world '" + world.name + "': bad cylinder");
  std::vector<Eigen::Vector2d> ring;
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * std::numbers::pi * i / segments;
    ring.push_back(center + radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  add_prism(world, ring, z0, z0 + height, material);
}

void add_desk(World& world, const Eigen::Vector2d& center, const Eigen::Vector2d& size, double height, double yaw,
              int material) {
  if (size.minCoeff() <= 0.0 || height <= 0.05) throw Error("world '" + world.name + "': bad desk size");
  add_box(world, {center.x(), center.y(), height - 0.02}, {size.x(), size.y(), 0.04}, yaw, material);
  const Eigen::Vector2d along(std::cos(yaw), std::sin(yaw));
  for (double side : {-1.0, 1.0}) {
    const Eigen::Vector2d c = center + side * (size.x() / 2 - 0.03) * along;
    add_box(world, {c.x(), c.y(), (height - 0.04) / 2}, {0.03, size.y() * 0.9, height - 0.04}, yaw, material);
  }
}

void add_mesh(World& world, const TriangleMesh& mesh, int material) {
  for (const auto& t : mesh.triangles) {
    add_polygon(world, {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]}, material);
  }
}

void add_floor_and_ceiling(World& world, int floor_material, int ceiling_material) {
  const Eigen::Vector2d a = world.floor_min, b = world.floor_max;
  const double h = world.ceiling_height;
  add_polygon(world, {{a.x(), a.y(), 0}, {b.x(), a.y(), 0}, {b.x(), b.y(), 0}, {a.x(), b.y(), 0}}, floor_material);
  add_polygon(world, {{a.x(), a.y(), h}, {a.x(), b.y(), h}, {b.x(), b.y(), h}, {b.x(), a.y(), h}}, ceiling_material);
}

}  // namespace fednav::sim
