// Camera model and renderer: known 3D points land on the pixels the pinhole-radtan model gives.
#include <fednav/sim/camera_renderer.hpp>
#include <fednav/sim/realism.hpp>
#include <fednav/sim/sensor_suite.hpp>
#include <fednav/sim/world_yaml.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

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
  // Every image effect off (each test switches on the one it looks at), global shutter.
  MarkerRoom() {
    config.noise = false;
    config.exposure_variation = 0.0;
    config.vignetting = 0.0;
    config.isp_blur = 0.0;
    config.motion_blur = false;
    config.auto_exposure.enabled = false;
    info.line_delay = 0.0;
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
  blurred.blur_samples = 8;  // renders averaged: the exact reference of the default blur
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

namespace fednav::sim {
namespace {

// Mean and variance of the difference of two frames over the pixels in [u0, u1] × [v0, v1], and
// the mean of the second frame there.
struct PatchStats {
  double mean = 0.0, difference_variance = 0.0;
};
PatchStats patch_stats(const CameraFrame& noisy, const CameraFrame& clean, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  double sum = 0.0, d1 = 0.0, d2 = 0.0;
  int n = 0;
  for (int v = static_cast<int>(std::min(a.y(), b.y())); v <= static_cast<int>(std::max(a.y(), b.y())); ++v)
    for (int u = static_cast<int>(std::min(a.x(), b.x())); u <= static_cast<int>(std::max(a.x(), b.x())); ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * clean.width + u;
      const double d = static_cast<double>(noisy.pixels[i]) - clean.pixels[i];
      sum += clean.pixels[i], d1 += d, d2 += d * d, ++n;
    }
  return {sum / n, d2 / n - (d1 / n) * (d1 / n)};
}

double frame_mean(const CameraFrame& f) {
  double sum = 0.0;
  for (std::uint8_t p : f.pixels) sum += p;
  return sum / static_cast<double>(f.pixels.size());
}

TEST_F(MarkerRoom, NoiseVarianceGrowsWithBrightnessAsShotPlusReadNoise) {
  const PinholeRadtan camera(info);
  const Eigen::Vector2d a = *camera.project(T_world_camera.inverse() * Eigen::Vector3d(6.0, 2.6, 2.0));
  const Eigen::Vector2d b = *camera.project(T_world_camera.inverse() * Eigen::Vector3d(6.0, 1.8, 1.6));
  for (double gain : {250.0, 60.0}) {
    CameraRenderConfig clean = config, noisy = config;
    clean.gain = noisy.gain = gain;
    noisy.noise = true;
    CameraRenderer renderer(world, *caster, textures, info, noisy, 1);
    const CameraFrame with_noise = render(noisy), without = render(clean);
    const PatchStats s = patch_stats(with_noise, without, a, b);
    const double sigma = renderer.noise_sigma(s.mean, 1.0);
    // Rounding adds up to 1/12 DN² on each frame.
    EXPECT_NEAR(s.difference_variance, sigma * sigma + 1.0 / 12.0, 0.08 * sigma * sigma + 1.0 / 12.0)
        << "gain " << gain << ", mean " << s.mean;
    const double electrons_per_dn = noisy.full_well / 255.0;
    EXPECT_NEAR(sigma * sigma, s.mean / electrons_per_dn + std::pow(noisy.read_noise / electrons_per_dn, 2), 1e-9);
  }
  CameraRenderConfig off = config;
  CameraRenderer quiet(world, *caster, textures, info, off, 1);
  EXPECT_EQ(quiet.noise_sigma(200.0, 1.0), 0.0);
  // With analogue gain both parts grow: σ² = g·DN/K + (g·read/K)².
  CameraRenderConfig on = config;
  on.noise = true;
  const CameraRenderer loud(world, *caster, textures, info, on, 1);
  const double k = on.full_well / 255.0;
  EXPECT_NEAR(std::pow(loud.noise_sigma(100.0, 4.0), 2), 4.0 * 100.0 / k + std::pow(4.0 * on.read_noise / k, 2), 1e-9);
}

TEST_F(MarkerRoom, AutoExposureBrightensADarkSceneWithinItsLag) {
  CameraRenderConfig dark = config;
  dark.gain = 20.0;  // 1/7 of the brightness the target needs: exposure to its longest, then gain
  dark.auto_exposure.enabled = true;
  const AutoExposureConfig& ae = dark.auto_exposure;
  CameraRenderer renderer(world, *caster, textures, info, dark, 1);
  const auto still = [&](Time) { return T_world_camera; };
  std::vector<double> means;
  for (int k = 0; k < 20; ++k) means.push_back(frame_mean(renderer.render(k / 30.0, still)));
  const double target = ae.target * 255.0;
  // The first frame is as dark as the fixed exposure makes it; the next one brightens by the
  // share `rate` of the log error only.
  EXPECT_LT(means[0], 0.25 * target);
  EXPECT_NEAR(std::log(means[1] / means[0]), ae.rate * std::log(target / means[0]), 0.1);
  EXPECT_LT(means[3], 0.8 * target);                               // still on its way after 0.1 s
  EXPECT_NEAR(means[19], target, (ae.dead_band + 0.03) * target);  // settled within 20 frames
  EXPECT_DOUBLE_EQ(renderer.exposure_time(), ae.max_exposure);
  EXPECT_GT(renderer.analogue_gain(), 1.5);
  // Off: every frame at the fixed exposure.
  CameraRenderConfig fixed = dark;
  fixed.auto_exposure.enabled = false;
  CameraRenderer steady(world, *caster, textures, info, fixed, 1);
  const CameraFrame first = steady.render(0.0, still);
  EXPECT_EQ(steady.render(1.0, still).pixels, first.pixels);
  EXPECT_EQ(steady.exposure_time(), fixed.exposure_time);
  EXPECT_EQ(steady.analogue_gain(), 1.0);
}

// Sub-pixel column where a row rises through `level` going right from u0.
double crossing(const CameraFrame& f, int row, int u0, double level) {
  const std::size_t r = static_cast<std::size_t>(row) * f.width;
  for (int u = u0; u + 1 < f.width; ++u) {
    const double a = f.pixels[r + u], b = f.pixels[r + u + 1];
    if (a < level && b >= level) return u + (level - a) / (b - a);
  }
  return -1.0;
}

// The 10–90 % rise of the box's right edge (black to the white wall) along the row through it.
double rise_width(const CameraFrame& f, const Eigen::Vector2d& edge, double wall) {
  const int row = static_cast<int>(std::lround(edge.y())), u0 = static_cast<int>(edge.x()) - 30;
  return crossing(f, row, u0, 0.9 * wall) - crossing(f, row, u0, 0.1 * wall);
}

TEST_F(MarkerRoom, MotionBlurLengthIsExposureTimesImageSpeed) {
  const double rate = 1.5;  // rad/s panning about the camera's vertical axis
  const auto panning = [&](Time t) { return T_world_camera * SE3(SO3::rot_y(rate * t), Eigen::Vector3d::Zero()); };
  const PinholeRadtan camera(info);
  const Eigen::Vector2d edge = *camera.project(T_world_camera.inverse() * Eigen::Vector3d(5.8, 2.3, 1.0));
  const CameraFrame sharp = CameraRenderer(world, *caster, textures, info, config, 1).render(0.0, panning);
  const double wall = sharp.pixels[static_cast<std::size_t>(std::lround(edge.y())) * sharp.width +
                                   static_cast<std::size_t>(edge.x()) + 25];
  EXPECT_LT(rise_width(sharp, edge, wall), 1.0);  // off: a step
  const double x = (edge.x() - info.cx) / info.fx;
  for (double exposure : {0.005, 0.02}) {
    CameraRenderConfig blurred = config;
    blurred.motion_blur = true;
    blurred.exposure_time = exposure;
    const CameraFrame f = CameraRenderer(world, *caster, textures, info, blurred, 1).render(0.0, panning);
    // A step smeared over L px rises from 10 % to 90 % over 0.8 L (plus up to a pixel of sampling).
    const double length = info.fx * rate * (1.0 + x * x) * exposure;
    EXPECT_NEAR(rise_width(f, edge, wall), 0.8 * length + 0.5, 1.0) << "exposure " << exposure;
    // The same as the exact blur: renders averaged over the exposure.
    CameraRenderConfig exact = blurred;
    exact.blur_samples = 24;
    const CameraFrame g = CameraRenderer(world, *caster, textures, info, exact, 1).render(0.0, panning);
    EXPECT_NEAR(rise_width(f, edge, wall), rise_width(g, edge, wall), 1.0) << "exposure " << exposure;
  }
}

TEST_F(MarkerRoom, RollingShutterRowDelaySkewsAMovingEdge) {
  const double rate = 3.0;  // rad/s
  const auto panning = [&](Time t) { return T_world_camera * SE3(SO3::rot_y(rate * t), Eigen::Vector3d::Zero()); };
  const PinholeRadtan camera(info);
  const Eigen::Vector2d top = *camera.project(T_world_camera.inverse() * Eigen::Vector3d(5.8, 2.3, 1.12));
  const Eigen::Vector2d bottom = *camera.project(T_world_camera.inverse() * Eigen::Vector3d(5.8, 2.3, 0.88));
  const auto skew = [&](const io::CameraInfo& c) {
    const CameraFrame f = CameraRenderer(world, *caster, textures, c, config, 1).render(0.0, panning);
    const int row_top = static_cast<int>(std::lround(top.y())), row_bottom = static_cast<int>(std::lround(bottom.y()));
    // The rows are exposed up to 30 ms after the frame time: the edge has moved up to ~40 px left
    // of where `top` projects; the rise is searched from the first black pixel of the box.
    const auto edge = [&](int row) {
      int u = static_cast<int>(top.x()) - 70;
      while (u < top.x() + 5 && f.pixels[static_cast<std::size_t>(row) * f.width + u] >= 10) ++u;
      return crossing(f, row, u, 100.0);
    };
    return std::pair{edge(row_bottom) - edge(row_top), row_bottom - row_top};
  };
  const auto [global_skew, rows] = skew(info);
  io::CameraInfo rolling = info;
  rolling.line_delay = 1e-4;
  const double x = (top.x() - info.cx) / info.fx;
  // Each later row sees the camera turned further: the edge shifts by fx·ω·line_delay per row.
  const double expected = info.fx * rate * (1.0 + x * x) * rolling.line_delay * rows;
  EXPECT_GT(expected, 3.0);
  EXPECT_NEAR(std::abs(skew(rolling).first - global_skew), expected, 0.15 * expected + 0.3);
}

TEST_F(MarkerRoom, ImageProcessingSmoothsEdgesAndNoiseAsAGaussianOfTheConfiguredWidth) {
  const PinholeRadtan camera(info);
  const Eigen::Vector2d edge = *camera.project(T_world_camera.inverse() * Eigen::Vector3d(5.8, 2.3, 1.0));
  const CameraFrame sharp = render(config);
  const double wall = sharp.pixels[static_cast<std::size_t>(std::lround(edge.y())) * sharp.width +
                                   static_cast<std::size_t>(edge.x()) + 25];
  EXPECT_LT(rise_width(sharp, edge, wall), 1.0);
  CameraRenderConfig smoothed = config;
  smoothed.isp_blur = 1.5;
  // A step through a Gaussian of σ rises from 10 % to 90 % over 2.56 σ.
  EXPECT_NEAR(rise_width(render(smoothed), edge, wall), 2.56 * 1.5, 0.6);
  // White noise through a 2-D Gaussian of σ keeps a share 1 / (4π σ²) of its variance.
  const Eigen::Vector2d a = *camera.project(T_world_camera.inverse() * Eigen::Vector3d(6.0, 2.6, 2.0));
  const Eigen::Vector2d b = *camera.project(T_world_camera.inverse() * Eigen::Vector3d(6.0, 1.8, 1.6));
  smoothed.isp_blur = 0.8;
  CameraRenderConfig noisy = smoothed;
  noisy.noise = true;
  const PatchStats s = patch_stats(render(noisy), render(smoothed), a, b);
  const double sigma = CameraRenderer(world, *caster, textures, info, noisy, 1).noise_sigma(s.mean, 1.0);
  const double kept = sigma * sigma / (4.0 * std::numbers::pi * 0.8 * 0.8);
  EXPECT_NEAR(s.difference_variance, kept + 1.0 / 12.0, 0.15 * kept + 1.0 / 12.0) << "mean " << s.mean;
}

TEST_F(MarkerRoom, VignettingHasTheCos4ShapeAndTheConfiguredCornerLoss) {
  CameraRenderConfig vignetted = config;
  vignetted.vignetting = 0.2;
  const CameraFrame flat = render(config), dark = render(vignetted);
  const PinholeRadtan camera(info);
  double corner_cos = 1.0;  // the darkest pixel is a corner
  for (const auto& [u, v] : {std::pair{0, 0}, std::pair{639, 0}, std::pair{0, 479}, std::pair{639, 479}})
    corner_cos = std::min(corner_cos, camera.unproject({u, v}).z());
  for (const auto& [u, v] : {std::pair{2, 2}, std::pair{160, 120}, std::pair{480, 400}, std::pair{320, 240}}) {
    const std::size_t i = static_cast<std::size_t>(v) * flat.width + u;
    ASSERT_GT(flat.pixels[i], 100) << u << ", " << v;
    const double c = camera.unproject({u, v}).z();
    const double expected = 1.0 - 0.2 * (1.0 - std::pow(c, 4)) / (1.0 - std::pow(corner_cos, 4));
    EXPECT_NEAR(static_cast<double>(dark.pixels[i]) / flat.pixels[i], expected, 0.01) << u << ", " << v;
  }
}

}  // namespace
}  // namespace fednav::sim

namespace fednav::sim {
namespace {

TEST(Realism, NoiseMeterAndEdgeWidthsMeasureWhatWasMade) {
  // Left half 60 DN, right half 180 DN with a linear ramp of 6 px between, plus white noise σ 2.
  io::Image8 image{320, 240, 1, std::vector<std::uint8_t>(320 * 240)};
  Rng rng(2, 2);
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const double ramp = std::clamp((u - 157.0) / 6.0, 0.0, 1.0);
      image.pixels[static_cast<std::size_t>(v) * 320 + u] =
          static_cast<std::uint8_t>(std::lround(60.0 + 120.0 * ramp + 2.0 * rng.normal()));
    }
  NoiseMeter meter;
  meter.add(image);
  int flat_bins = 0;  // the two halves' bins (32–64 and 160–192 DN); blocks on the ramp fall between
  for (const NoiseBin& b : meter.bins()) {
    if (b.brightness != 48.0 && b.brightness != 176.0) continue;
    ++flat_bins;
    EXPECT_NEAR(b.sigma, 2.0, 0.25) << b.brightness;
  }
  EXPECT_EQ(flat_bins, 2);
  io::Image8 clean = image;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u)
      clean.pixels[static_cast<std::size_t>(v) * 320 + u] =
          static_cast<std::uint8_t>(std::lround(60.0 + 120.0 * std::clamp((u - 157.0) / 6.0, 0.0, 1.0)));
  const std::vector<double> widths = edge_widths(clean);
  ASSERT_EQ(widths.size(), 120U);  // one edge on every second row
  for (double w : widths) EXPECT_EQ(w, 6.0);
}

}  // namespace
}  // namespace fednav::sim
