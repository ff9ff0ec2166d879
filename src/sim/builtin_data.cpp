// The built-in worlds and paths, embedded so that `--world office` and `--path zigzag` need no
// files. Copies of configs/worlds/*.yaml and configs/paths/*.yaml: edit both;
// tests/sim/world_path_yaml_test.cpp (WorldYaml.BuiltInsAreTheFilesInConfigs) checks that they stay identical.
#include <fednav/sim/path_yaml.hpp>
#include <fednav/sim/world_yaml.hpp>

#include <array>
#include <string_view>

namespace fednav::sim {

namespace {

constexpr std::string_view kOfficeWorld =
    R"yaml(# The built-in 'office' world of fednav (also compiled into the program: `--world office`).
# 36 m x 22 m floor, 3 m ceiling. South half: open-plan office (desks along the south wall,
# shelves on the brick west wall, pillars, posters). Middle: a 32 m corridor whose stretch
# x = 10..24.5 m is deliberately featureless (plain white walls, plain vinyl floor, no doors).
# North half: four rooms with open doors (one door leaf of glass). The east wall is a long
# untextured white wall. A glass partition in the corridor's south wall looks onto the open-plan area.
# Units: metres, degrees. World frame: x east, y north, z up; floor at z = 0.
name: office
materials:
  - {name: white, texture: plain, albedo: 0.85, reflectivity: 0.80}
  - {name: ceiling, texture: plain, albedo: 0.90, reflectivity: 0.80}
  - {name: brick, texture: brick, albedo: 0.45, reflectivity: 0.40}
  - {name: wood, texture: wood, albedo: 0.50, reflectivity: 0.50}
  - {name: carpet, texture: carpet, albedo: 0.35, reflectivity: 0.30}
  - {name: vinyl, texture: plain, albedo: 0.60, reflectivity: 0.50}
  - {name: poster, texture: poster, albedo: 0.60, reflectivity: 0.60}
  - {name: concrete, texture: concrete, albedo: 0.60, reflectivity: 0.50}
  - {name: books, texture: poster, albedo: 0.45, reflectivity: 0.45}
  - {name: glass, texture: plain, albedo: 0.30, reflectivity: 0.10, glass: true}
floor: {min: [0, 0], max: [36, 22], material: carpet}
ceiling: {height: 3.0, material: ceiling}
objects:
  # Outer walls: brick on the west, long plain white walls elsewhere.
  - {type: wall, from: [0, 0.1], to: [36, 0.1], thickness: 0.2, material: white}
  - {type: wall, from: [0.1, 0.2], to: [0.1, 21.8], thickness: 0.2, material: brick}
  - {type: wall, from: [0, 21.9], to: [36, 21.9], thickness: 0.2, material: white}
  - {type: wall, from: [35.9, 0.2], to: [35.9, 21.8], thickness: 0.2, material: white}
  # Corridor y = 10..12.5 m. South wall with two wide openings to the open-plan area and a glass
  # partition (x = 6.6..8.4 m).
  - {type: wall, from: [0.2, 10], to: [2.5, 10], thickness: 0.15, material: white}
  - {type: wall, from: [4.5, 10], to: [6.6, 10], thickness: 0.15, material: white}
  - {type: wall, from: [6.6, 10], to: [8.4, 10], thickness: 0.02, material: glass}
  - {type: wall, from: [8.4, 10], to: [30.5, 10], thickness: 0.15, material: white}
  - {type: wall, from: [32.5, 10], to: [35.8, 10], thickness: 0.15, material: white}
  # North corridor wall with the doors of the four rooms (1 m gaps).
  - {type: wall, from: [0.2, 12.5], to: [3, 12.5], thickness: 0.15, material: white}
  - {type: wall, from: [4, 12.5], to: [9, 12.5], thickness: 0.15, material: white}
  - {type: wall, from: [10, 12.5], to: [24.5, 12.5], thickness: 0.15, material: white}
  - {type: wall, from: [25.5, 12.5], to: [31, 12.5], thickness: 0.15, material: white}
  - {type: wall, from: [32, 12.5], to: [35.8, 12.5], thickness: 0.15, material: white}
  # Featureless stretch: plain vinyl over the carpet from x = 10 to 24.5 m.
  - {type: box, center: [17.25, 11.25, 0.0025], size: [14.5, 2.35, 0.005], material: vinyl}
  # Room walls and open door leaves (the one at x = 25.45 m of glass).
  - {type: wall, from: [8, 12.6], to: [8, 21.8], thickness: 0.15, material: white}
  - {type: wall, from: [16, 12.6], to: [16, 21.8], thickness: 0.15, material: brick}
  - {type: wall, from: [26, 12.6], to: [26, 21.8], thickness: 0.15, material: white}
  - {type: wall, from: [3.95, 12.6], to: [3.95, 13.5], thickness: 0.04, height: 2.1, material: wood}
  - {type: wall, from: [9.95, 12.6], to: [9.95, 13.5], thickness: 0.04, height: 2.1, material: wood}
  - {type: wall, from: [25.45, 12.6], to: [25.45, 13.5], thickness: 0.04, height: 2.1, material: glass}
  - {type: wall, from: [31.95, 12.6], to: [31.95, 13.5], thickness: 0.04, height: 2.1, material: wood}
  # Rooms: desks, a meeting table, shelves, posters.
  - {type: desk, center: [4, 18], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [2, 15.5], size: [1.6, 0.8], height: 0.75, yaw_deg: 90, material: wood}
  - {type: box, center: [7.6, 17, 1.0], size: [0.5, 2.4, 2.0], material: books}
  - {type: desk, center: [12, 17], size: [3.0, 1.2], height: 0.75, material: wood}
  - {type: box, center: [12, 21.79, 1.5], size: [1.2, 0.02, 0.9], material: poster}
  - {type: box, center: [9.5, 21.79, 1.5], size: [0.8, 0.02, 1.1], material: poster}
  - {type: desk, center: [19, 16], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [22, 16], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [20.5, 19.5], size: [1.6, 0.8], height: 0.75, yaw_deg: 180, material: wood}
  - {type: box, center: [25.55, 18, 1.0], size: [0.4, 3.0, 2.0], material: books}
  - {type: desk, center: [29, 17], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [33, 17], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: box, center: [30, 21.79, 1.4], size: [1.0, 0.02, 1.4], material: poster}
  # Open-plan area y = 0.2..9.9 m: a row of desks along the south wall ...
  - {type: desk, center: [2.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [4.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [6.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [8.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [10.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [12.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [14.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [16.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [18.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [20.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [22.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  - {type: desk, center: [24.5, 1.0], size: [1.6, 0.8], height: 0.75, material: wood}
  # ... shelves on the brick west wall, pillars, plant pots, and posters.
  - {type: box, center: [0.45, 3, 1.0], size: [0.5, 1.8, 2.0], material: books}
  - {type: box, center: [0.45, 5, 1.0], size: [0.5, 1.8, 2.0], material: books}
  - {type: box, center: [0.45, 7, 1.0], size: [0.5, 1.8, 2.0], material: books}
  - {type: cylinder, center: [8, 3.2], radius: 0.3, material: concrete}
  - {type: cylinder, center: [16, 3.2], radius: 0.3, material: concrete}
  - {type: cylinder, center: [24, 3.2], radius: 0.3, material: concrete}
  - {type: cylinder, center: [12, 7.5], radius: 0.3, material: concrete}
  - {type: cylinder, center: [20, 7.5], radius: 0.3, material: concrete}
  - {type: cylinder, center: [30, 1.0], radius: 0.25, height: 0.8, material: wood}
  - {type: cylinder, center: [35.3, 9.3], radius: 0.25, height: 0.8, material: wood}
  - {type: box, center: [6, 9.915, 1.5], size: [1.0, 0.02, 1.4], material: poster}
  - {type: box, center: [9, 9.915, 1.5], size: [1.0, 0.02, 1.4], material: poster}
  - {type: box, center: [13, 9.915, 1.5], size: [1.0, 0.02, 1.4], material: poster}
  - {type: box, center: [17, 9.915, 1.5], size: [1.0, 0.02, 1.4], material: poster}
  - {type: box, center: [21, 9.915, 1.5], size: [1.0, 0.02, 1.4], material: poster}
  - {type: box, center: [25, 9.915, 1.5], size: [1.0, 0.02, 1.4], material: poster}
  - {type: box, center: [28, 9.915, 1.5], size: [1.0, 0.02, 1.4], material: poster}
  - {type: box, center: [4, 0.21, 1.7], size: [1.2, 0.02, 0.9], material: poster}
  - {type: box, center: [10, 0.21, 1.7], size: [1.2, 0.02, 0.9], material: poster}
  - {type: box, center: [16, 0.21, 1.7], size: [1.2, 0.02, 0.9], material: poster}
  - {type: box, center: [22, 0.21, 1.7], size: [1.2, 0.02, 0.9], material: poster}
)yaml";

constexpr std::string_view kBoxRoomWorld =
    R"yaml(# A 6 m x 4 m x 3 m empty box room, used by the tests (known planes x = 0, 6; y = 0, 4; z = 0, 3).
name: box_room
materials:
  - {name: white, texture: plain, albedo: 0.85, reflectivity: 0.8}
  - {name: poster, texture: poster, albedo: 0.6, reflectivity: 0.6}
floor: {min: [-1, -1], max: [7, 5], material: white}
ceiling: {height: 3.0, material: white}
objects:
  # Walls 1 m thick outside the room, so their inner faces are exactly the planes above.
  - {type: wall, from: [-1, -0.5], to: [7, -0.5], thickness: 1.0, material: white}
  - {type: wall, from: [-1, 4.5], to: [7, 4.5], thickness: 1.0, material: white}
  - {type: wall, from: [-0.5, 0], to: [-0.5, 4], thickness: 1.0, material: poster}
  - {type: wall, from: [6.5, 0], to: [6.5, 4], thickness: 1.0, material: poster}
)yaml";

constexpr std::string_view kZigzagPath =
    R"yaml(# The paper's zigzag path (Table 2), in the open-plan area of the built-in office world
# (also compiled into the program: `--path zigzag`). Start at the first waypoint, end at the last.
# Six zigzag legs across the open-plan area, then north through the east opening into the corridor
# and west into its featureless stretch (x = 10..24.5 m: plain walls, plain floor), where it ends:
# about 12 s of driving there (and the final standstill), for the degeneracy handling downstream.
name: zigzag
waypoints:
  - {x: 4, y: 4}
  - {x: 8, y: 7.5}
  - {x: 12, y: 3}
  - {x: 16, y: 7.5}
  - {x: 20, y: 3}
  - {x: 24, y: 7.5}
  - {x: 28, y: 3}
  - {x: 31.5, y: 7}
  - {x: 31.5, y: 11.25}
  - {x: 20, y: 11.25}
corner_radius: 0.6
cruise_speed: 0.4
max_acceleration: 0.25
max_yaw_rate: 0.5
standstill: 6
body_height: 0.1
unevenness_deg: 0.3
)yaml";

constexpr std::string_view kCirclePath =
    R"yaml(# The paper's circle path (Table 3): one counter-clockwise lap that closes on itself, in the east
# part of the open-plan area of the built-in office world (also compiled in: `--path circle`).
name: circle
circle: {center: [32, 5], radius: 2.5, start_angle_deg: -90, laps: 1}
cruise_speed: 0.3
max_acceleration: 0.25
max_yaw_rate: 0.5
standstill: 6
body_height: 0.1
unevenness_deg: 0.3
)yaml";

struct Builtin {
  std::string_view name;
  std::string_view yaml;
};

constexpr std::array<Builtin, 2> kWorlds = {{{"office", kOfficeWorld}, {"box_room", kBoxRoomWorld}}};
constexpr std::array<Builtin, 2> kPaths = {{{"zigzag", kZigzagPath}, {"circle", kCirclePath}}};

/// The text of the entry called `name`, or "" when there is none.
std::string find_builtin(const std::array<Builtin, 2>& table, const std::string& name) {
  for (const Builtin& b : table) {
    if (b.name == name) return std::string(b.yaml);
  }
  return "";
}

}  // namespace

std::vector<std::string> builtin_world_names() {
  std::vector<std::string> out;
  for (const Builtin& b : kWorlds) out.emplace_back(b.name);
  return out;
}

std::string builtin_world_yaml(const std::string& name) { return find_builtin(kWorlds, name); }

std::string builtin_path_yaml(const std::string& name) { return find_builtin(kPaths, name); }

}  // namespace fednav::sim
