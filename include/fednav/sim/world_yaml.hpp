#pragma once
/// @file
/// Worlds from YAML (strict: unknown keys, missing fields, empty or degenerate geometry are errors
/// naming the file and the key). The layout:
///
///     name: office
///     floor: {min: [x, y], max: [x, y], material: carpet}     # metres
///     ceiling: {height: 3.0, material: ceiling}
///     materials:
///       - {name: white, texture: plain|poster|wood|carpet|brick|concrete, albedo: 0.85, reflectivity: 0.8}
///       - {name: pane, albedo: 0.3, reflectivity: 0.1, glass: true}   # LiDAR beams mostly pass through
///     objects:
///       - {type: wall, from: [x, y], to: [x, y], thickness: 0.2, height: 3.0, z0: 0, material: white}
///       - {type: box, center: [x, y, z], size: [sx, sy, sz], yaw_deg: 0, material: wood}
///       - {type: desk, center: [x, y], size: [w, d], height: 0.75, yaw_deg: 0, material: wood}
///       - {type: cylinder, center: [x, y], radius: 0.3, height: 3.0, z0: 0, material: concrete}
///       - {type: mesh, file: chair.ply, position: [x, y, z], yaw_deg: 0, pitch_deg: 0, roll_deg: 0,
///          scale: 1.0, material: wood}        # PLY or OBJ (sim/mesh_io.hpp), path relative to this file
///
/// Geometry is checked: objects inside the floor (meshes: every vertex inside the room), positive
/// sizes, no degenerate mesh triangles, and no two objects interpenetrating nor a mesh intersecting
/// itself (touching is fine; sim/solid_overlap.hpp); the error names `objects[i]`.
///
/// The built-in worlds (`office`, `box_room`) are also in configs/worlds/*.yaml.

#include <fednav/sim/world.hpp>

#include <string>
#include <vector>

namespace fednav::sim {

/// Parses world YAML text; `source` names it in errors; relative mesh files are found in `base_dir`
/// (the current folder when empty).
[[nodiscard]] World parse_world(const std::string& text, const std::string& source, const std::string& base_dir = "");
/// A built-in world by name, or a world file. Throws FileError naming the file and key.
[[nodiscard]] World load_world(const std::string& name_or_file);

/// The YAML text of a built-in world; empty when `name` is not built in.
[[nodiscard]] std::string builtin_world_yaml(const std::string& name);
/// Names of the built-in worlds.
[[nodiscard]] std::vector<std::string> builtin_world_names();

}  // namespace fednav::sim
