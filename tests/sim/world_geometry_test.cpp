// Bad world geometry: interpenetrating objects are errors naming both objects; touching is fine.
// A path through a wall or off the floor names the path file, the leg and the time.
#include <fednav/core/error.hpp>
#include <fednav/sim/path_yaml.hpp>
#include <fednav/sim/solid_overlap.hpp>
#include <fednav/sim/world_yaml.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace fednav::sim {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const std::string kHead = R"(name: room
materials:
  - {name: white, texture: plain, albedo: 0.85, reflectivity: 0.8}
floor: {min: [0, 0], max: [10, 10], material: white}
ceiling: {height: 3.0, material: white}
objects:
  - {type: wall, from: [0, 5], to: [4, 5], thickness: 0.2, material: white}
)";

std::string world_error(const std::string& objects) {
  try {
    (void)parse_world(kHead + objects, "bad_world.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(WorldGeometry, InterpenetratingBoxesAreAnErrorNamingBoth) {
  const std::string message = world_error(
      "  - {type: box, center: [7, 7, 0.5], size: [1, 1, 1], material: white}\n"
      "  - {type: box, center: [7.5, 7.2, 0.5], size: [1, 1, 1], yaw_deg: 30, material: white}\n");
  EXPECT_THAT(message, AllOf(HasSubstr("bad_world.yaml"), HasSubstr("'objects[2]'"), HasSubstr("objects[1] (a box)"),
                             HasSubstr("interpenetrates")));
}

TEST(WorldGeometry, AWallCrossingAPillarIsAnError) {
  EXPECT_THAT(world_error("  - {type: cylinder, center: [2, 5.1], radius: 0.3, material: white}\n"),
              AllOf(HasSubstr("'objects[1]'"), HasSubstr("a cylinder"), HasSubstr("objects[0] (a wall)")));
  // Stacked: a box standing on a box is fine, one sunk 1 cm into it is not.
  const std::string lower = "  - {type: box, center: [7, 7, 0.5], size: [1, 1, 1], material: white}\n";
  EXPECT_EQ(world_error(lower + "  - {type: box, center: [7, 7, 1.25], size: [0.5, 0.5, 0.5], material: white}\n"),
            "no error");
  EXPECT_THAT(world_error(lower + "  - {type: box, center: [7, 7, 1.24], size: [0.5, 0.5, 0.5], material: white}\n"),
              AllOf(HasSubstr("'objects[2]'"), HasSubstr("0.01 m")));
}

TEST(WorldGeometry, TouchingObjectsAreFine) {
  // A poster flush on the wall, a wall meeting it at a right angle, a shelf against it, a desk.
  EXPECT_EQ(world_error("  - {type: box, center: [2, 5.11, 1.5], size: [1, 0.02, 1], material: white}\n"
                        "  - {type: wall, from: [4.1, 5.1], to: [4.1, 9], thickness: 0.2, material: white}\n"
                        "  - {type: box, center: [3, 4.65, 1], size: [1, 0.3, 2], material: white}\n"
                        "  - {type: desk, center: [2, 2], size: [1.6, 0.8], height: 0.75, material: white}\n"),
            "no error");
  for (const char* name : {"office", "box_room"}) EXPECT_NO_THROW((void)load_world(name)) << name;
}

TEST(WorldGeometry, EmptyOrDegenerateGeometryIsAnError) {
  EXPECT_THAT(world_error("  - {type: box, center: [7, 7, 0.5], size: [1, 1, 0], material: white}\n"),
              AllOf(HasSubstr("objects[1].size"), HasSubstr("positive")));
  EXPECT_THAT(world_error("  - {type: wall, from: [7, 7], to: [7, 7], material: white}\n"),
              AllOf(HasSubstr("objects[1].to"), HasSubstr("zero length")));
  EXPECT_THAT(world_error("  - {type: cylinder, center: [7, 7], radius: 0, material: white}\n"),
              AllOf(HasSubstr("objects[1].radius"), HasSubstr("positive")));
  EXPECT_THAT(world_error("  - {type: desk, center: [7, 7], size: [1, 1], height: 0.01, material: white}\n"),
              HasSubstr("objects[1]"));
}

TEST(SolidOverlap, DepthOfTwoUnitCubesIsTheirOverlap) {
  const auto cube = [](double x) {
    return prism_part(Footprint{{{x, 0}, {x + 1, 0}, {x + 1, 1}, {x, 1}}, 0.0, 1.0, 0}, static_cast<int>(x * 10));
  };
  EXPECT_NEAR(overlap_depth(cube(0), cube(0.7)), 0.3, 1e-12);
  EXPECT_LE(overlap_depth(cube(0), cube(1.0)), 1e-12);  // touching
  EXPECT_LT(overlap_depth(cube(0), cube(1.5)), 0.0);
  // Triangles: crossing, sharing an edge, coplanar and overlapping.
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  const ConvexPart t = triangle_part(a, b, c, 0, 0);
  EXPECT_GT(overlap_depth(t, triangle_part({0.2, 0.2, -0.5}, {0.2, 0.2, 0.5}, {0.6, 0.1, 0.0}, 0, 1)), 0.01);
  EXPECT_LE(overlap_depth(t, triangle_part(b, c, {1, 1, 0.3}, 0, 1)), 1e-12);
  EXPECT_LE(overlap_depth(t, triangle_part(b, c, {1, 1, 0}, 0, 1)), 1e-12);
  EXPECT_GT(overlap_depth(t, triangle_part({0.1, 0.1, 0}, {0.9, 0.1, 0}, {0.1, 0.9, 0}, 0, 1)), -1e-12);
  const auto found =
      find_interpenetration({t, triangle_part({0.2, 0.2, -0.5}, {0.2, 0.2, 0.5}, {0.6, 0.1, 0.0}, 0, 1)});
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->first, 0U);
  EXPECT_EQ(found->second, 1U);
}

std::string path_error(const std::string& text) {
  const World w = parse_world(kHead, "room.yaml");
  const auto caster = make_ray_caster(w);
  try {
    const PathSpec p = parse_path(text, "bad_path.yaml");
    check_path_in_world(p, GroundTruth(p.route(), p.motion), w, *caster);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(PathInWorld, APathThroughAWallNamesTheFileTheLegAndTheTime) {
  EXPECT_EQ(path_error("name: p\nwaypoints: [{x: 6, y: 2}, {x: 6, y: 8}, {x: 8, y: 8}]\n"), "no error");
  EXPECT_THAT(path_error("name: p\nwaypoints: [{x: 6, y: 2}, {x: 2, y: 2}, {x: 2, y: 8}]\n"),
              AllOf(HasSubstr("bad_path.yaml"), HasSubstr("'waypoints'"), HasSubstr("obstacle"),
                    HasSubstr("between waypoints[1] and waypoints[2]"), HasSubstr("t = ")));
  EXPECT_THAT(path_error("name: p\nwaypoints: [{x: 6, y: 2}, {x: 6, y: 8}, {x: 12, y: 8}]\n"),
              AllOf(HasSubstr("bad_path.yaml"), HasSubstr("leaves the floor"),
                    HasSubstr("between waypoints[1] and waypoints[2]")));
  EXPECT_THAT(path_error("name: p\ncircle: {center: [2, 7], radius: 2.5}\n"),
              AllOf(HasSubstr("'circle'"), HasSubstr("on the circle"), HasSubstr("t = ")));
}

}  // namespace
}  // namespace fednav::sim
