#include <fednav/core/error.hpp>
#include <fednav/io/config_map.hpp>
#include <fednav/io/text_table.hpp>
#include <fednav/sim/mesh_io.hpp>
#include <fednav/sim/solid_overlap.hpp>
#include <fednav/sim/world_yaml.hpp>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <numbers>

namespace fednav::sim {
namespace {

using io::ConfigMap;

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Vector2d read_xy(ConfigMap& m, const std::string& key) {
  std::vector<double> v;
  m.require(key, v);
  if (v.size() != 2) m.fail(key, "expected [x, y], got " + std::to_string(v.size()) + " numbers");
  return {v[0], v[1]};
}

Eigen::Vector3d read_xyz(ConfigMap& m, const std::string& key) {
  std::vector<double> v;
  m.require(key, v);
  if (v.size() != 3) m.fail(key, "expected [x, y, z], got " + std::to_string(v.size()) + " numbers");
  return {v[0], v[1], v[2]};
}

double read_positive(ConfigMap& m, const std::string& key, double fallback, bool required) {
  double v = fallback;
  if (required)
    m.require(key, v);
  else
    m.read(key, v);
  if (!(v > 0.0)) m.fail(key, "must be positive");
  return v;
}

TextureKind texture_kind(const ConfigMap& m, const std::string& name) {
  if (name == "plain") return TextureKind::plain;
  if (name == "poster") return TextureKind::poster;
  if (name == "wood") return TextureKind::wood;
  if (name == "carpet") return TextureKind::carpet;
  if (name == "brick") return TextureKind::brick;
  if (name == "concrete") return TextureKind::concrete;
  m.fail("texture", "unknown texture '" + name + "' (plain, poster, wood, carpet, brick, concrete)");
}

int material_of(ConfigMap& m, const World& world) {
  std::string name;
  m.require("material", name);
  const int index = world.material_index(name);
  if (index < 0) m.fail("material", "unknown material '" + name + "'");
  return index;
}

void check_inside_floor(ConfigMap& m, const std::string& key, const World& w, const Eigen::Vector2d& p) {
  const double tol = 1e-6;
  if ((p.array() < w.floor_min.array() - tol).any() || (p.array() > w.floor_max.array() + tol).any()) {
    m.fail(key, "lies outside the floor");
  }
}

// A mesh object: the file (relative to the world file), placed by position, yaw/pitch/roll (ZYX)
// and a uniform scale; it must lie inside the room and have no degenerate triangles.
void add_mesh_object(ConfigMap& o, World& world, const std::string& base_dir, int material, int object,
                     std::vector<ConvexPart>& parts) {
  std::string file;
  o.require("file", file);
  std::filesystem::path mesh_path(file);
  if (mesh_path.is_relative() && !base_dir.empty()) mesh_path = std::filesystem::path(base_dir) / mesh_path;
  TriangleMesh mesh;
  try {
    mesh = read_mesh(mesh_path.string());
  } catch (const Error& e) {
    o.fail("file", e.what());
  }
  const Eigen::Vector3d position = read_xyz(o, "position");
  double yaw_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0, scale = 1.0;
  o.read("yaw_deg", yaw_deg);
  o.read("pitch_deg", pitch_deg);
  o.read("roll_deg", roll_deg);
  scale = read_positive(o, "scale", 1.0, false);
  const Eigen::Matrix3d R_world_mesh = (Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
                                        Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
                                        Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitX()))
                                           .toRotationMatrix();
  for (Eigen::Vector3d& v : mesh.vertices) v = position + R_world_mesh * (scale * v);
  const double tol = 1e-6;
  for (const auto& t : mesh.triangles) {
    for (std::uint32_t i : t) {
      const Eigen::Vector3d& v = mesh.vertices[i];
      if ((v.head<2>().array() < world.floor_min.array() - tol).any() ||
          (v.head<2>().array() > world.floor_max.array() + tol).any() || v.z() < -tol ||
          v.z() > world.ceiling_height + tol) {
        o.fail("position", fmt::format("vertex {} of mesh '{}' lands at ({:.3f}, {:.3f}, {:.3f}), outside the room", i,
                                       file, v.x(), v.y(), v.z()));
      }
    }
  }
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    const auto& t = mesh.triangles[k];
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    if ((b - a).cross(c - a).norm() < 1e-10) {
      o.fail("file", fmt::format("face {} of mesh '{}' is degenerate (zero area)", mesh.triangle_polygon[k], file));
    }
    parts.push_back(triangle_part(a, b, c, object, static_cast<int>(mesh.triangle_polygon[k])));
  }
  add_mesh(world, mesh, material);
}

void add_object(ConfigMap& o, World& world, const std::string& base_dir, int object, std::vector<ConvexPart>& parts) {
  std::string type;
  o.require("type", type);
  const int material = material_of(o, world);
  const std::size_t first_footprint = world.footprints.size();
  double z0 = 0.0;
  double yaw_deg = 0.0;
  if (type == "wall") {
    const Eigen::Vector2d from = read_xy(o, "from"), to = read_xy(o, "to");
    check_inside_floor(o, "from", world, from);
    check_inside_floor(o, "to", world, to);
    if ((to - from).norm() < 1e-3) o.fail("to", "the wall has zero length");
    o.read("z0", z0);
    add_wall(world, from, to, read_positive(o, "thickness", 0.2, false), z0,
             read_positive(o, "height", world.ceiling_height, false), material);
  } else if (type == "box") {
    const Eigen::Vector3d center = read_xyz(o, "center"), size = read_xyz(o, "size");
    if (size.minCoeff() <= 0.0) o.fail("size", "every side must be positive");
    check_inside_floor(o, "center", world, center.head<2>());
    o.read("yaw_deg", yaw_deg);
    add_box(world, center, size, yaw_deg * kDeg, material);
  } else if (type == "desk") {
    const Eigen::Vector2d center = read_xy(o, "center"), size = read_xy(o, "size");
    if (size.minCoeff() <= 0.0) o.fail("size", "width and depth must be positive");
    check_inside_floor(o, "center", world, center);
    o.read("yaw_deg", yaw_deg);
    add_desk(world, center, size, read_positive(o, "height", 0.75, false), yaw_deg * kDeg, material);
  } else if (type == "cylinder") {
    const Eigen::Vector2d center = read_xy(o, "center");
    check_inside_floor(o, "center", world, center);
    o.read("z0", z0);
    add_cylinder(world, center, read_positive(o, "radius", 0.0, true), z0,
                 read_positive(o, "height", world.ceiling_height, false), material);
  } else if (type == "mesh") {
    add_mesh_object(o, world, base_dir, material, object, parts);
  } else {
    o.fail("type", "unknown object type '" + type + "' (wall, box, desk, cylinder, mesh)");
  }
  for (std::size_t f = first_footprint; f < world.footprints.size(); ++f)
    parts.push_back(prism_part(world.footprints[f], object));
  o.reject_unknown_keys();
}

// Objects must not interpenetrate; the error names the later object of the first such pair.
void check_interpenetration(const ConfigMap& top, const std::vector<ConvexPart>& parts,
                            const std::vector<std::string>& types) {
  const auto found = find_interpenetration(parts);
  if (!found) return;
  const ConvexPart &a = parts[found->first], &b = parts[found->second];
  const auto name = [&](const ConvexPart& p) {
    return fmt::format("objects[{}] (a {})", p.object, types[static_cast<std::size_t>(p.object)]);
  };
  const std::string key = fmt::format("objects[{}]", b.object);
  if (a.object == b.object && a.mesh_face == b.mesh_face) {
    top.fail(key, fmt::format("face {} of the mesh is not a convex polygon: its triangles overlap by {:.3g} m",
                              b.mesh_face, found->depth));
  }
  if (a.object == b.object) {
    top.fail(key, fmt::format("the mesh intersects itself: faces {} and {} cross (by {:.3g} m)", a.mesh_face,
                              b.mesh_face, found->depth));
  }
  const auto side = [&](const ConvexPart& p) {
    return p.mesh_face >= 0 ? fmt::format("face {} of {}", p.mesh_face, name(p)) : name(p);
  };
  top.fail(key, fmt::format("{} interpenetrates {} by {:.3g} m", side(b), side(a), found->depth));
}

}  // namespace

World parse_world(const std::string& text, const std::string& source, const std::string& base_dir) {
  ConfigMap top = ConfigMap::parse(text, source);
  World world;
  top.require("name", world.name);
  for (ConfigMap& m : top.children("materials")) {
    Material material;
    m.require("name", material.name);
    if (world.material_index(material.name) >= 0) m.fail("name", "material '" + material.name + "' defined twice");
    std::string texture = "plain";
    m.read("texture", texture);
    material.texture = texture_kind(m, texture);
    m.read("albedo", material.albedo);
    m.read("reflectivity", material.reflectivity);
    m.read("glass", material.glass);
    if (material.albedo < 0.0 || material.albedo > 1.0) m.fail("albedo", "must be in [0, 1]");
    if (material.reflectivity < 0.0 || material.reflectivity > 1.0) m.fail("reflectivity", "must be in [0, 1]");
    m.reject_unknown_keys();
    world.materials.push_back(material);
  }
  if (world.materials.empty()) top.fail("materials", "required: at least one material");
  ConfigMap floor = top.child("floor");
  world.floor_min = read_xy(floor, "min");
  world.floor_max = read_xy(floor, "max");
  if ((world.floor_max - world.floor_min).minCoeff() <= 0.0)
    floor.fail("max", "the floor has no area (max must exceed min)");
  const int floor_material = material_of(floor, world);
  floor.reject_unknown_keys();
  ConfigMap ceiling = top.child("ceiling");
  world.ceiling_height = read_positive(ceiling, "height", 0.0, true);
  const int ceiling_material = material_of(ceiling, world);
  ceiling.reject_unknown_keys();
  add_floor_and_ceiling(world, floor_material, ceiling_material);
  std::vector<ConfigMap> objects = top.children("objects");
  if (objects.empty()) top.fail("objects", "required: a world needs at least one object (walls, boxes, ...)");
  std::vector<ConvexPart> parts;
  std::vector<std::string> types;
  for (ConfigMap& o : objects) {
    try {
      std::string type;
      o.read("type", type);
      types.push_back(type);
      add_object(o, world, base_dir, static_cast<int>(types.size() - 1), parts);
    } catch (const FileError&) {
      throw;
    } catch (const Error& e) {
      // Geometry errors from the builders: add the file and the object's key.
      const std::string message = e.what();
      if (message.rfind(source, 0) == 0) throw;
      o.fail("type", message);
    }
  }
  check_interpenetration(top, parts, types);
  top.reject_unknown_keys();
  return world;
}

World load_world(const std::string& name_or_file) {
  const std::string text = builtin_world_yaml(name_or_file);
  if (!text.empty()) return parse_world(text, "built-in world '" + name_or_file + "'");
  if (!std::filesystem::exists(name_or_file)) {
    std::string names;
    for (const auto& n : builtin_world_names()) names += (names.empty() ? "" : ", ") + n;
    throw FileError(name_or_file, "no such world file and not a built-in world (" + names + ")");
  }
  return parse_world(io::read_text_file(name_or_file), name_or_file,
                     std::filesystem::path(name_or_file).parent_path().string());
}

}  // namespace fednav::sim
