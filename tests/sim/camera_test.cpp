// Camera model and renderer: known 3D points land on the pixels the pinhole-radtan model gives.
#include <fednav/sim/camera_renderer.hpp>
#include <fednav/sim/sensor_suite.hpp>
#include <fednav/sim/world_yaml.hpp>

#include <gtest/gtest.h>

#include <algorithm>

namespace fednav::sim {
namespace {

TEST(PinholeRadtan, ProjectsAsTheFormulaSaysAndUnprojectsBack) {
  const io::CameraInfo info = default_sensor_suite().camera;
  const PinholeRadtan camera(info);
  const Eigen::Vector3d p(0.5, -0.3, 2.0);
  const auto uv = camera.project(p);
  ASSERT_TRUE(uv.has_value());
  const double x = 0.25, y = -0.15, r2 = x * x + y * y;
  const auto& [k1, k2, p1, p2] = info.distortion;
  const double radial = 1 + k1 * r2 + k2 * r2 * r2;
  const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  EXPECT_NEAR(uv->x(), info.fx * xd + info.cx, 1e-9);
  EXPECT_NEAR(uv->y(), info.fy * yd + info.cy, 1e-9);
  EXPECT_LT((camera.unproject(*uv) - p.normalized()).norm(), 1e-9);
  EXPECT_FALSE(camera.project({0, 0, -1}).has_value());
  EXPECT_FALSE(camera.project({10, 0, 1}).has_value());
}

// A white room with a black box in front of the x = 6 wall.
const char* kMarkerWorld = R"(
name: marker_room
materials:
  - {name: white, texture: plain, albedo: 0.9, reflectivity: 0.8}
  - {name: black, texture: plain, albedo: 0.0, reflectivity: 0.1}
  - {name: poster, texture: poster, albedo: 0.6, reflectivity: 0.6}
floor: {min: [-1, -1], max: [7, 5], material: white}
ceiling: {height: 3.0, material: white}
objects:
  - {type: wall, from: [-1, -0.5], to: [7, -0.5], thickness: 1.0, material: poster}
  - {type: wall, from: [-1, 4.5], to: [7, 4.5], thickness: 1.0, material: white}
  - {type: wall, from: [-0.5, 0], to: [-0.5, 4], thickness: 1.0, material: white}
  - {type: wall, from: [6.5, 0], to: [6.5, 4], thickness: 1.0, material: white}
  - {type: box, center: [5.9, 2.5, 1.0], size: [0.2, 0.4, 0.3], material: black}
)";

struct MarkerRoom : ::testing::Test {
  World world = parse_world(kMarkerWorld, "marker_room");
  std::unique_ptr<RayCaster> caster = make_ray_caster(world);
  TextureBank textures{world, 1};
  io::CameraInfo info = default_sensor_suite().camera;
  CameraRenderConfig config;
  // Camera at (2, 2.2, 1.2) looking along +x, slightly yawed.
  SE3 T_world_camera{
      SO3::rot_z(0.1) * SO3(Eigen::Matrix3d((Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished())),
      Eigen::Vector3d(2.0, 2.2, 1.2)};
  MarkerRoom() {
    config.noise_sigma = 0.0;
    config.exposure_variation = 0.0;
    config.vignetting = 0.0;
  }
  CameraFrame render(const CameraRenderConfig& c) {
    CameraRenderer renderer(world, *caster, textures, info, c, 1);
    return renderer.render(0.0, [&](Time) { return T_world_camera; });
  }
};

TEST_F(MarkerRoom, TheBoxAppearsWhereItsCornersProject) {
  const CameraFrame frame = render(config);
  const PinholeRadtan camera(info);
  const auto pixel = [&](const Eigen::Vector3d& p_world) {
    return *camera.project(T_world_camera.inverse() * p_world);
  };
  const auto grey = [&](const Eigen::Vector2d& uv) {
    return frame.pixels[static_cast<std::size_t>(std::lround(uv.y())) * frame.width +
                        static_cast<std::size_t>(std::lround(uv.x()))];
  };
  // The front face of the box is x = 5.8, y in [2.3, 2.7], z in [0.85, 1.15].
  EXPECT_EQ(grey(pixel({5.8, 2.5, 1.0})), 0);
  for (double y : {2.3, 2.7})
    for (double z : {0.85, 1.15}) {
      const Eigen::Vector2d corner = pixel({5.8, y, z});
      const Eigen::Vector2d inward = (pixel({5.8, 2.5, 1.0}) - corner).normalized();
      EXPECT_EQ(grey(corner + 2.0 * inward), 0) << "inside corner " << y << " " << z;
      EXPECT_GT(grey(corner - 2.0 * inward), 150) << "outside corner " << y << " " << z;
    }
}

TEST_F(MarkerRoom, BlockSpeedUpGivesTheSameImageAsOneRayPerPixel) {
  CameraRenderConfig every_pixel = config;
  every_pixel.block = 1;
  const CameraFrame fast = render(config), exact = render(every_pixel);
  std::size_t different = 0;
  for (std::size_t i = 0; i < fast.pixels.size(); ++i) different += fast.pixels[i] != exact.pixels[i];
  EXPECT_EQ(different, 0U);
}

TEST_F(MarkerRoom, WhiteWallsAreNearlyUniform) {
  const CameraFrame frame = render(config);
  // A patch of the plain wall x = 6 above the box.
  const PinholeRadtan camera(info);
  const Eigen::Vector2d a = *camera.project(T_world_camera.inverse() * Eigen::Vector3d(6.0, 2.6, 2.0));
  const Eigen::Vector2d b = *camera.project(T_world_camera.inverse() * Eigen::Vector3d(6.0, 1.8, 1.6));
  int lo = 255, hi = 0;
  for (int v = static_cast<int>(std::min(a.y(), b.y())); v <= static_cast<int>(std::max(a.y(), b.y())); ++v)
    for (int u = static_cast<int>(std::min(a.x(), b.x())); u <= static_cast<int>(std::max(a.x(), b.x())); ++u) {
      const int g = frame.pixels[static_cast<std::size_t>(v) * frame.width + u];
      lo = std::min(lo, g), hi = std::max(hi, g);
    }
  EXPECT_LE(hi - lo, 1);
  EXPECT_GT(lo, 150);
}

}  // namespace
}  // namespace fednav::sim

namespace fednav::sim {
namespace {

TEST_F(MarkerRoom, RollingShutterExposesRowsAtTheirOwnTimes) {
  io::CameraInfo global = info;
  info.line_delay = 1e-4;  // 48 ms from the first to the last row
  const auto still = [&](Time) { return T_world_camera; };
  const auto turning = [&](Time t) { return SE3(SO3::rot_z(2.0 * t), Eigen::Vector3d::Zero()) * T_world_camera; };
  CameraRenderer rolling(world, *caster, textures, info, config, 1),
      global_shutter(world, *caster, textures, global, config, 1);
  EXPECT_EQ(rolling.render(0.0, still).pixels, global_shutter.render(0.0, still).pixels);
  const CameraFrame r = rolling.render(0.0, turning), g = global_shutter.render(0.0, turning);
  // The first row is exposed at t = 0 in both; later rows differ once the camera has turned.
  EXPECT_TRUE(std::equal(r.pixels.begin(), r.pixels.begin() + r.width, g.pixels.begin()));
  EXPECT_FALSE(std::equal(r.pixels.end() - r.width, r.pixels.end(), g.pixels.end() - g.width));
}

}  // namespace
}  // namespace fednav::sim

namespace fednav::sim {
namespace {

// Sum of squared differences between horizontal neighbours: high for sharp edges.
double gradient_energy(const CameraFrame& f) {
  double e = 0.0;
  for (int v = 0; v < f.height; ++v)
    for (int u = 0; u + 1 < f.width; ++u) {
      const double d =
          f.pixels[static_cast<std::size_t>(v) * f.width + u + 1] - f.pixels[static_cast<std::size_t>(v) * f.width + u];
      e += d * d;
    }
  return e;
}

TEST_F(MarkerRoom, MotionBlurSmoothsAMovingEdgeAndLeavesAStillImageAsItIs) {
  CameraRenderConfig blurred = config;
  blurred.blur_samples = 8;
  blurred.exposure_time = 0.02;
  const auto still = [&](Time) { return T_world_camera; };
  // Panning at 1.5 rad/s about the camera's own vertical axis: ~14 px of smear over the exposure.
  const auto panning = [&](Time t) { return T_world_camera * SE3(SO3::rot_y(1.5 * t), Eigen::Vector3d::Zero()); };
  CameraRenderer sharp(world, *caster, textures, info, config, 1), smeared(world, *caster, textures, info, blurred, 1);
  EXPECT_EQ(sharp.render(0.0, still).pixels, smeared.render(0.0, still).pixels);
  const CameraFrame sharp_frame = sharp.render(0.0, panning), blurred_frame = smeared.render(0.0, panning);
  const double e_sharp = gradient_energy(sharp_frame), e_blur = gradient_energy(blurred_frame);
  EXPECT_LT(e_blur, 0.5 * e_sharp) << "sharp " << e_sharp << ", blurred " << e_blur;
  // The black box's vertical edge: a step in the sharp frame, a ramp over several pixels when blurred.
  const PinholeRadtan camera(info);
  const Eigen::Vector2d edge = *camera.project(T_world_camera.inverse() * Eigen::Vector3d(5.8, 2.3, 1.0));
  const auto transition = [&](const CameraFrame& f) {  // pixels strictly between black and the wall's grey
    const std::size_t row = static_cast<std::size_t>(std::lround(edge.y())) * f.width;
    int n = 0;
    for (int u = std::max(0, static_cast<int>(edge.x()) - 40); u < std::min(f.width, static_cast<int>(edge.x()) + 40);
         ++u) {
      n += f.pixels[row + u] > 20 && f.pixels[row + u] < 150;
    }
    return n;
  };
  EXPECT_LE(transition(sharp_frame), 2);
  EXPECT_GE(transition(blurred_frame), 6);
}

}  // namespace
}  // namespace fednav::sim
