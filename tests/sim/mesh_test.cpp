// Triangle meshes from PLY and OBJ: readers against hand-written cubes, bad input, and a mesh cube in
// a world ray-cast at its analytic distance.
#include <fednav/core/error.hpp>
#include <fednav/sim/mesh_io.hpp>
#include <fednav/sim/ray_caster.hpp>
#include <fednav/sim/world_yaml.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>

namespace fs = std::filesystem;

namespace fednav::sim {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

// The cube [-0.5, 0.5]² x [0, 1]: 8 corners, 6 quads, counter-clockwise seen from outside.
const std::vector<Eigen::Vector3d> kCorners = {{-0.5, -0.5, 0}, {0.5, -0.5, 0}, {0.5, 0.5, 0}, {-0.5, 0.5, 0},
                                               {-0.5, -0.5, 1}, {0.5, -0.5, 1}, {0.5, 0.5, 1}, {-0.5, 0.5, 1}};
const std::vector<std::array<int, 4>> kQuads = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

struct MeshFiles : ::testing::Test {
  fs::path dir = fs::temp_directory_path() /
                 ("fednav_mesh_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  MeshFiles() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~MeshFiles() override { fs::remove_all(dir); }
  MeshFiles(const MeshFiles&) = delete;
  MeshFiles& operator=(const MeshFiles&) = delete;

  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  static std::string cube_obj() {
    std::ostringstream s;
    s << "# a cube\no cube\n";
    for (const auto& c : kCorners) s << "v " << c.x() << ' ' << c.y() << ' ' << c.z() << '\n';
    s << "vn 0 0 1\nusemtl grey\n";
    for (const auto& q : kQuads)
      s << "f " << q[0] + 1 << "//1 " << q[1] + 1 << "//1 " << q[2] + 1 << "//1 " << q[3] + 1 << "//1\n";
    return s.str();
  }
  static std::string ply_header(const std::string& format, std::size_t vertices, std::size_t faces) {
    return "ply\nformat " + format + " 1.0\ncomment a cube\nelement vertex " + std::to_string(vertices) +
           "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nelement face " +
           std::to_string(faces) + "\nproperty list uchar int vertex_indices\nend_header\n";
  }
  static std::string cube_ply_ascii() {
    std::ostringstream s;
    s << ply_header("ascii", 8, 12) << std::fixed << std::setprecision(6);
    for (const auto& c : kCorners) s << c.x() << ' ' << c.y() << ' ' << c.z() << " 200\n";
    for (const auto& q : kQuads)
      s << "3 " << q[0] << ' ' << q[1] << ' ' << q[2] << "\n3 " << q[0] << ' ' << q[2] << ' ' << q[3] << '\n';
    return s.str();
  }
  static std::string cube_ply_binary() {
    std::string s = ply_header("binary_little_endian", 8, 12);
    const auto put = [&](const auto v) { s.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
    for (const auto& c : kCorners) {
      put(static_cast<float>(c.x()));
      put(static_cast<float>(c.y()));
      put(static_cast<float>(c.z()));
      put(static_cast<unsigned char>(200));
    }
    for (const auto& q : kQuads) {
      for (const std::array<int, 3> t : {std::array{q[0], q[1], q[2]}, std::array{q[0], q[2], q[3]}}) {
        put(static_cast<unsigned char>(3));
        for (int i : t) put(static_cast<std::int32_t>(i));
      }
    }
    return s;
  }
  std::string world_with(const std::string& object) const {
    const std::string text = R"(name: mesh_room
materials:
  - {name: white, texture: plain, albedo: 0.85, reflectivity: 0.8}
floor: {min: [0, 0], max: [10, 10], material: white}
ceiling: {height: 3.0, material: white}
objects:
  - {type: box, center: [9, 9, 0.5], size: [1, 1, 1], material: white}
)" + object;
    return write("world.yaml", text);
  }
  static std::string error_of(const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  }
};

void expect_cube(const TriangleMesh& m) {
  ASSERT_EQ(m.vertices.size(), 8U);
  ASSERT_EQ(m.triangles.size(), 12U);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_LT((m.vertices[i] - kCorners[i]).norm(), 1e-6) << i;
  // Every triangle faces outwards: its normal points away from the cube centre.
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
    EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3 - Eigen::Vector3d(0, 0, 0.5)), 0.0);
  }
}

TEST_F(MeshFiles, ObjQuadsAreFanTriangulated) {
  const TriangleMesh m = read_mesh(write("cube.OBJ", cube_obj()));
  expect_cube(m);
  EXPECT_EQ(m.triangle_polygon, (std::vector<std::uint32_t>{0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5}));
  EXPECT_EQ(m.triangles[1], (std::array<std::uint32_t, 3>{0, 2, 1}));
  // Negative (relative) indices and a pentagon.
  const TriangleMesh p =
      read_obj(write("penta.obj", "v 0 0 0\nv 1 0 0\nv 1.5 1 0\nv 0.5 1.5 0\nv -0.5 1 0\nf -5 -4 -3 -2 -1\n"));
  EXPECT_EQ(p.triangles.size(), 3U);
  EXPECT_EQ(p.triangles[2], (std::array<std::uint32_t, 3>{0, 3, 4}));
}

TEST_F(MeshFiles, AsciiAndBinaryPlyGiveTheSameCube) {
  const TriangleMesh a = read_mesh(write("cube_ascii.ply", cube_ply_ascii()));
  const TriangleMesh b = read_mesh(write("cube_binary.ply", cube_ply_binary()));
  expect_cube(a);
  expect_cube(b);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangle_polygon, b.triangle_polygon);
}

TEST_F(MeshFiles, BadFilesAreErrorsNamingTheFileAndThePlace) {
  const auto ply_error = [&](const std::string& bytes) {
    const std::string path = write("bad.ply", bytes);
    return error_of([&] { (void)read_mesh(path); });
  };
  const auto obj_error = [&](const std::string& text) {
    const std::string path = write("bad.obj", text);
    return error_of([&] { (void)read_mesh(path); });
  };
  const std::string binary = cube_ply_binary();
  EXPECT_THAT(ply_error(binary.substr(0, binary.size() - 7)),
              AllOf(HasSubstr("bad.ply"), HasSubstr("truncated"), HasSubstr("face 11")));
  EXPECT_THAT(ply_error(binary.substr(0, 60)), AllOf(HasSubstr("bad.ply"), HasSubstr("truncated")));
  EXPECT_THAT(ply_error(binary + "x"), HasSubstr("after the last element"));
  std::string ascii = cube_ply_ascii();
  EXPECT_THAT(ply_error(ascii.substr(0, ascii.size() - 4)), AllOf(HasSubstr("truncated"), HasSubstr("face 11")));
  std::string out_of_range = ascii;
  out_of_range.replace(out_of_range.rfind("7\n"), 1, "8");
  EXPECT_THAT(ply_error(out_of_range), AllOf(HasSubstr("bad.ply"), HasSubstr("face 11"), HasSubstr("out of range")));
  std::string nan = ascii;
  nan.replace(nan.find("0.500000 0.500000 1.000000"), 8, "nan     ");
  EXPECT_THAT(ply_error(nan), AllOf(HasSubstr("vertex 6"), HasSubstr("non-finite")));
  std::string word = ascii;
  word.replace(word.find("0.500000 0.500000 1.000000"), 8, "abc     ");
  EXPECT_THAT(ply_error(word), AllOf(HasSubstr("bad.ply:"), HasSubstr("vertex 6"), HasSubstr("'abc'")));
  EXPECT_THAT(ply_error("ply\nformat binary_big_endian 1.0\nend_header\n"), HasSubstr("big-endian"));
  EXPECT_THAT(ply_error("solid cube\n"), HasSubstr("not a PLY file"));
  EXPECT_THAT(ply_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"), HasSubstr("end_header"));
  EXPECT_THAT(
      ply_error(
          "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
          "0 0 0\n1 0 0\n0 1 0\n"),
      HasSubstr("no faces"));
  EXPECT_THAT(ply_error("ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nend_header\n"),
              HasSubstr("more than the file can hold"));
  EXPECT_THAT(obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
              AllOf(HasSubstr("bad.obj:4"), HasSubstr("out of range")));
  EXPECT_THAT(obj_error("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"),
              AllOf(HasSubstr("bad.obj:2"), HasSubstr("non-finite")));
  EXPECT_THAT(obj_error("v 0 0 0\nv 1 0 0\nf 1 2\n"), AllOf(HasSubstr("bad.obj:3"), HasSubstr("at least 3")));
  EXPECT_THAT(obj_error("v 0 0 0\n"), HasSubstr("no faces"));
  EXPECT_THAT(obj_error("v 0 0 0\ncurv 0 1 1 2\n"), AllOf(HasSubstr("bad.obj:2"), HasSubstr("'curv'")));
  EXPECT_THAT(error_of([&] { (void)read_mesh((dir / "missing.ply").string()); }),
              AllOf(HasSubstr("missing.ply"), HasSubstr("no such")));
  EXPECT_THAT(error_of([&] { (void)read_mesh(write("cube.stl", "solid")); }), HasSubstr("unknown mesh format"));
}

TEST_F(MeshFiles, RayCastOnAMeshCubeGivesTheAnalyticDistance) {
  write("cube.obj", cube_obj());
  // Scale 2, yawed 30°, standing on the floor at (5, 5): a 2 m cube. The file is found next to the world.
  const World world = load_world(
      world_with("  - {type: mesh, file: cube.obj, position: [5, 5, 0], yaw_deg: 30, scale: 2, material: white}\n"));
  const auto caster = make_ray_caster(world);
  const double yaw = 30.0 * std::numbers::pi / 180.0;
  for (double y : {4.6, 5.0, 5.2}) {
    const Eigen::Vector3d origin(2.0, y, 1.0);
    const auto hit = caster->intersect(origin, Eigen::Vector3d::UnitX(), 100.0);
    ASSERT_TRUE(hit.has_value());
    // The face with outward normal n = −(cos 30°, sin 30°) at distance 1 from the centre: n·(p − c) = 1.
    const Eigen::Vector3d n(-std::cos(yaw), -std::sin(yaw), 0.0);
    const double expected = (1.0 - n.dot(origin - Eigen::Vector3d(5, 5, 1))) / n.x();
    EXPECT_NEAR(hit->distance, expected, 1e-9) << y;
    EXPECT_LT((hit->normal - n).norm(), 1e-9);
  }
  // Straight down onto the top (z = 2).
  const auto top = caster->intersect({5.2, 5.1, 2.9}, -Eigen::Vector3d::UnitZ(), 100.0);
  ASSERT_TRUE(top.has_value());
  EXPECT_NEAR(top->distance, 0.9, 1e-9);
}

TEST_F(MeshFiles, BadMeshObjectsAreErrorsNamingTheObject) {
  write("cube.obj", cube_obj());
  const auto world_error = [&](const std::string& object) {
    const std::string path = world_with(object);
    return error_of([&] { (void)load_world(path); });
  };
  EXPECT_EQ(world_error("  - {type: mesh, file: cube.obj, position: [5, 5, 0], material: white}\n"), "no error");
  EXPECT_THAT(world_error("  - {type: mesh, file: nothere.ply, position: [5, 5, 0], material: white}\n"),
              AllOf(HasSubstr("world.yaml"), HasSubstr("objects[1].file"), HasSubstr("nothere.ply")));
  EXPECT_THAT(world_error("  - {type: mesh, file: cube.obj, position: [9.8, 5, 0], material: white}\n"),
              AllOf(HasSubstr("objects[1].position"), HasSubstr("outside the room")));
  EXPECT_THAT(world_error("  - {type: mesh, file: cube.obj, position: [5, 5, 0], scale: -1, material: white}\n"),
              HasSubstr("objects[1].scale"));
  EXPECT_THAT(world_error("  - {type: mesh, file: cube.obj, position: [5, 5, 0], colour: red, material: white}\n"),
              AllOf(HasSubstr("objects[1].colour"), HasSubstr("unknown key")));
  // The cube sunk into the box at (9, 9).
  EXPECT_THAT(world_error("  - {type: mesh, file: cube.obj, position: [8.3, 8.3, 0], material: white}\n"),
              AllOf(HasSubstr("'objects[1]'"), HasSubstr("objects[1] (a mesh)"), HasSubstr("objects[0] (a box)"),
                    HasSubstr("interpenetrates")));
  // Two triangles crossing each other; a triangle with collinear corners.
  write("crossing.obj", "v 2 2 0.5\nv 4 2 0.5\nv 2 4 0.5\nv 2.5 2.5 0\nv 2.5 2.5 1\nv 3 2.2 0.5\nf 1 2 3\nf 4 5 6\n");
  EXPECT_THAT(world_error("  - {type: mesh, file: crossing.obj, position: [0, 0, 0], material: white}\n"),
              AllOf(HasSubstr("'objects[1]'"), HasSubstr("intersects itself"), HasSubstr("faces 0 and 1")));
  write("flat.obj", "v 2 2 0.5\nv 4 2 0.5\nv 2 4 0.5\nv 3 3 0.5\nv 5 5 0.5\nf 1 2 3\nf 1 4 5\n");
  EXPECT_THAT(world_error("  - {type: mesh, file: flat.obj, position: [0, 0, 0], material: white}\n"),
              AllOf(HasSubstr("objects[1].file"), HasSubstr("face 1"), HasSubstr("degenerate")));
  // Two cubes overlapping.
  EXPECT_THAT(world_error("  - {type: mesh, file: cube.obj, position: [5, 5, 0], material: white}\n"
                          "  - {type: mesh, file: cube.obj, position: [5.5, 5.5, 0.5], material: white}\n"),
              AllOf(HasSubstr("'objects[2]'"), HasSubstr("objects[1] (a mesh)")));
}

}  // namespace
}  // namespace fednav::sim
