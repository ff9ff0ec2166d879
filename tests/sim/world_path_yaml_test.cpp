// Bad world and path YAML: errors name the file and the field.
#include <fednav/core/error.hpp>
#include <fednav/io/sensors_yaml.hpp>
#include <fednav/io/text_table.hpp>
#include <fednav/sim/path_yaml.hpp>
#include <fednav/sim/sensor_suite.hpp>
#include <fednav/sim/world_yaml.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace fednav::sim {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const std::string kRoom = R"(name: room
materials:
  - {name: white, texture: plain, albedo: 0.85, reflectivity: 0.8}
floor: {min: [0, 0], max: [10, 10], material: white}
ceiling: {height: 3.0, material: white}
objects:
  - {type: wall, from: [5, 0], to: [5, 8], thickness: 0.2, material: white}
)";

std::string world_error(const std::string& text) {
  try {
    (void)parse_world(text, "bad_world.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(WorldYaml, ParsesAValidWorld) {
  const World w = parse_world(kRoom, "room.yaml");
  EXPECT_EQ(w.name, "room");
  EXPECT_GT(w.triangles.size(), 2U);
  EXPECT_EQ(w.triangles.size(), w.triangle_face.size());
}

TEST(WorldYaml, ErrorsNameTheFileAndTheKey) {
  auto with = [](const std::string& from, const std::string& to) {
    std::string t = kRoom;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_THAT(world_error(kRoom + "colour: red\n"),
              AllOf(HasSubstr("bad_world.yaml"), HasSubstr("'colour'"), HasSubstr("unknown key")));
  EXPECT_THAT(world_error(with("thickness: 0.2", "thicknes: 0.2")),
              AllOf(HasSubstr("bad_world.yaml"), HasSubstr("objects[0].thicknes")));
  EXPECT_THAT(world_error(with("0.2, material: white}", "0.2, material: gold}")),
              AllOf(HasSubstr("objects[0].material"), HasSubstr("gold")));
  EXPECT_THAT(world_error(with("to: [5, 8]", "to: [5, 0]")),
              AllOf(HasSubstr("objects[0].to"), HasSubstr("zero length")));
  EXPECT_THAT(world_error(with("max: [10, 10]", "max: [0, 10]")), AllOf(HasSubstr("floor.max"), HasSubstr("no area")));
  EXPECT_THAT(
      world_error(with("type: wall, from: [5, 0], to: [5, 8]", "type: box, center: [5, 5, 1], size: [1, 0, 1]")),
      AllOf(HasSubstr("objects[0].size"), HasSubstr("positive")));
  EXPECT_THAT(world_error(kRoom.substr(0, kRoom.find("objects:"))),
              AllOf(HasSubstr("bad_world.yaml"), HasSubstr("'objects'")));
  EXPECT_THAT(world_error(with("from: [5, 0]", "from: [50, 0]")),
              AllOf(HasSubstr("objects[0].from"), HasSubstr("outside the floor")));
  EXPECT_THAT(world_error(with("type: wall", "type: sphere")),
              AllOf(HasSubstr("objects[0].type"), HasSubstr("sphere")));
}

TEST(WorldYaml, UnknownWorldNameOrFileIsAnError) {
  EXPECT_THAT([] { (void)load_world("/no/such/world.yaml"); },
              ::testing::ThrowsMessage<Error>(AllOf(HasSubstr("/no/such/world.yaml"), HasSubstr("office"))));
}

TEST(WorldYaml, BuiltInsAreTheFilesInConfigs) {
  for (const char* name : {"office", "box_room"}) {
    EXPECT_EQ(builtin_world_yaml(name),
              io::read_text_file(std::string(FEDNAV_SOURCE_DIR) + "/configs/worlds/" + name + ".yaml"))
        << name;
  }
  for (const char* name : {"zigzag", "circle"}) {
    EXPECT_EQ(builtin_path_yaml(name),
              io::read_text_file(std::string(FEDNAV_SOURCE_DIR) + "/configs/paths/" + name + ".yaml"))
        << name;
  }
}

TEST(WorldYaml, OfficeHasTheRequiredSize) {
  const World office = load_world("office");
  EXPECT_GE(office.floor_max.x() - office.floor_min.x(), 30.0);
  EXPECT_GE(office.floor_max.y() - office.floor_min.y(), 20.0);
}

TEST(WorldYaml, GlassIsAMaterialFlag) {
  const World office = load_world("office");
  int glass_faces = 0;
  for (const Face& f : office.faces) glass_faces += office.materials[static_cast<std::size_t>(f.material)].glass;
  EXPECT_TRUE(office.materials[static_cast<std::size_t>(office.material_index("glass"))].glass);
  EXPECT_FALSE(office.materials[static_cast<std::size_t>(office.material_index("white"))].glass);
  EXPECT_EQ(glass_faces, 9);  // the partition's 4 sides, the door leaf's 4 and its top (walls have no bottom)
  EXPECT_THAT(world_error("name: w\nmaterials:\n  - {name: g, glass: maybe}\n"), HasSubstr("glass"));
}

std::string path_error(const std::string& text, const std::string& world_text = kRoom) {
  try {
    const PathSpec p = parse_path(text, "bad_path.yaml");
    const World w = parse_world(world_text, "room.yaml");
    const auto caster = make_ray_caster(w);
    check_path_in_world(p, GroundTruth(p.route(), p.motion), w, *caster);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(PathYaml, ErrorsNameTheFileAndTheField) {
  const std::string ok = "name: p\nwaypoints: [{x: 2, y: 2}, {x: 2, y: 8}, {x: 3, y: 9}]\n";
  EXPECT_EQ(path_error(ok), "no error");
  EXPECT_THAT(path_error("name: p\nwaypoints: [{x: 2, y: 2}, {x: 8, y: 2}]\n"),
              AllOf(HasSubstr("bad_path.yaml"), HasSubstr("'waypoints'"), HasSubstr("obstacle")));
  EXPECT_THAT(path_error("name: p\nwaypoints: [{x: 2, y: 2}, {x: 2, y: 12}]\n"),
              AllOf(HasSubstr("bad_path.yaml"), HasSubstr("'waypoints'"), HasSubstr("leaves the floor")));
  EXPECT_THAT(path_error("name: p\ncircle: {center: [2.5, 5], radius: 4}\n"),
              AllOf(HasSubstr("bad_path.yaml"), HasSubstr("'circle'")));
  EXPECT_THAT(path_error(ok + "speed: 3\n"),
              AllOf(HasSubstr("bad_path.yaml"), HasSubstr("'speed'"), HasSubstr("unknown key")));
  EXPECT_THAT(path_error(ok + "standstill: 2\n"), AllOf(HasSubstr("'standstill'"), HasSubstr("[5, 600]")));
  EXPECT_THAT(path_error(ok + "cruise_speed: 2\n"), HasSubstr("'cruise_speed'"));
  EXPECT_THAT(path_error("name: p\nwaypoints: [{x: 2, y: 2}]\n"),
              AllOf(HasSubstr("'waypoints'"), HasSubstr("at least 2")));
  EXPECT_THAT(path_error("name: p\nwaypoints: [{x: 2, y: 2, z: 1}, {x: 2, y: 5}]\n"), HasSubstr("waypoints[0].z"));
  EXPECT_THAT(path_error("name: p\n"), HasSubstr("exactly one of"));
}

TEST(PathYaml, BuiltInPathsFitTheOffice) {
  const World office = load_world("office");
  const auto caster = make_ray_caster(office);
  const std::string corridor = std::string(FEDNAV_SOURCE_DIR) + "/configs/paths/corridor.yaml";
  for (const std::string& name : {std::string("zigzag"), std::string("circle"), corridor}) {
    const PathSpec p = load_path(name);
    EXPECT_NO_THROW(check_path_in_world(p, GroundTruth(p.route(), p.motion), office, *caster)) << name;
  }
}

// The featureless corridor stretch of the office (x = 10..24.5 m between the corridor walls) is
// where feature-based vision and LiDAR registration degenerate: the zigzag drives through it.
TEST(PathYaml, ZigzagDrivesThroughTheFeaturelessCorridor) {
  const PathSpec p = load_path("zigzag");
  const GroundTruth truth(p.route(), p.motion);
  double moving = 0.0, still = 0.0;
  const double dt = 0.01;
  for (double t = 0.0; t <= truth.duration(); t += dt) {
    const NavState s = truth.at(t);
    const Eigen::Vector3d x = s.T_world_body.translation();
    if (x.x() < 10.0 || x.x() > 24.5 || x.y() < 10.075 || x.y() > 12.425) continue;
    (s.v_world.norm() > 0.05 ? moving : still) += dt;
  }
  EXPECT_GT(moving, 10.0);
  EXPECT_LT(moving, 15.0);
  EXPECT_GE(still, p.motion.standstill);  // it ends there
  const PathSpec c = load_path("circle");
  const GroundTruth circle(c.route(), c.motion);
  for (double t = 0.0; t <= circle.duration(); t += 0.1) EXPECT_LT(circle.at(t).T_world_body.translation().y(), 10.0);
}

}  // namespace
}  // namespace fednav::sim

namespace fednav::sim {
namespace {

TEST(SensorsConfig, ConfigsSensorsYamlDescribesTheDefaultSuite) {
  const io::SensorsInfo file = io::read_sensors_yaml(std::string(FEDNAV_SOURCE_DIR) + "/configs/sensors.yaml");
  const io::SensorsInfo built_in = describe(default_sensor_suite());
  ASSERT_TRUE(file.imu && file.mag && file.camera && file.lidar);
  EXPECT_EQ(file.imu->gyroscope_noise_density, built_in.imu->gyroscope_noise_density);
  EXPECT_EQ(file.imu->accelerometer_random_walk, built_in.imu->accelerometer_random_walk);
  EXPECT_EQ(file.camera->fx, built_in.camera->fx);
  EXPECT_EQ(file.camera->distortion, built_in.camera->distortion);
  EXPECT_LT((file.camera->T_body_sensor.matrix() - built_in.camera->T_body_sensor.matrix()).norm(), 1e-12);
  EXPECT_LT((file.lidar->T_body_sensor.matrix() - built_in.lidar->T_body_sensor.matrix()).norm(), 1e-12);
  EXPECT_EQ(file.lidar->azimuth_step_deg, built_in.lidar->azimuth_step_deg);
  EXPECT_EQ(file.mag->noise_sigma, built_in.mag->noise_sigma);
}

}  // namespace
}  // namespace fednav::sim
