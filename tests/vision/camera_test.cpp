// Camera checks and undistortion: bad intrinsics are errors, the remap table inverts the
// simulator's radial-tangential projection.
#include <fednav/core/error.hpp>
#include <fednav/sim/camera_model.hpp>
#include <fednav/sim/sensor_suite.hpp>
#include <fednav/vision/camera.hpp>
#include <fednav/vision/direct_odometry.hpp>
#include <fednav/vision/orb_odometry.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fednav::vision {
namespace {

PinholeCamera good_camera() { return {640, 480, 460, 460, 319.5, 239.5, {-0.12, 0.02, 0.0005, -0.0003}}; }

TEST(Camera, BadIntrinsicsAreErrors) {
  EXPECT_NO_THROW(validate(good_camera()));
  PinholeCamera c = good_camera();
  c.fx = 0;
  EXPECT_THROW(validate(c), Error);
  c = good_camera();
  c.fy = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validate(c), Error);
  c = good_camera();
  c.cx = 700;
  EXPECT_THROW(validate(c), Error);
  c = good_camera();
  c.width = 0;
  EXPECT_THROW(validate(c), Error);
  c = good_camera();
  c.distortion[0] = -2.0;  // folds the image back on itself
  EXPECT_THROW(validate(c), Error);
  c = good_camera();
  c.distortion[3] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(validate(c), Error);
  c = good_camera();
  c.fx = -460;
  EXPECT_THROW((void)make_direct_odometry(c), Error);
  EXPECT_THROW((void)make_orb_odometry(c), Error);
}

TEST(Camera, FrameOfTheWrongSizeIsAnError) {
  const Undistorter undistorter(good_camera());
  CameraFrame frame{0.0, 320, 240, std::vector<std::uint8_t>(320 * 240, 0)};
  EXPECT_THROW((void)undistorter.apply(frame), Error);
  frame = {0.0, 640, 480, std::vector<std::uint8_t>(100, 0)};
  EXPECT_THROW((void)undistorter.apply(frame), Error);
}

TEST(Camera, UndistortionInvertsTheSimulatorsProjection) {
  const PinholeCamera camera = good_camera();
  io::CameraInfo info = sim::default_sensor_suite().camera;
  info.fx = camera.fx;
  info.fy = camera.fy;
  info.cx = camera.cx;
  info.cy = camera.cy;
  info.distortion = camera.distortion;
  const sim::PinholeRadtan model(info);
  // A smooth pattern on the ideal (undistorted) image plane, seen through the lens.
  const auto pattern = [&](double x, double y) { return 128.0 + 60.0 * std::sin(9.0 * x) * std::cos(7.0 * y); };
  CameraFrame frame{0.0, 640, 480, std::vector<std::uint8_t>(640 * 480)};
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector2d xy = model.undistort({(u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy});
      frame.pixels[static_cast<std::size_t>(v) * 640 + u] =
          static_cast<std::uint8_t>(std::lround(pattern(xy.x(), xy.y())));
    }
  }
  const ImageF out = Undistorter(camera).apply(frame);
  double worst = 0;
  for (int v = 40; v < 440; v += 7) {
    for (int u = 40; u < 600; u += 7) {
      const double expected = pattern((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy);
      worst = std::max(worst, std::abs(out.at(u, v) - expected));
    }
  }
  EXPECT_LT(worst, 2.0);  // rounding to 8 bits plus bilinear interpolation
}

TEST(Pyramid, LevelsHalveAndKeepTheIntrinsicsConsistent) {
  ImageF image{64, 48, std::vector<float>(64 * 48)};
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) {
      image.data[static_cast<std::size_t>(y) * 64 + x] = static_cast<float>(2 * x + 3 * y);
    }
  }
  const ImagePyramid p = build_pyramid(image, 100, 100, 31.5, 23.5, 3);
  ASSERT_EQ(p.levels.size(), 2u);  // 16x12 would be below the 16-px minimum
  EXPECT_EQ(p.levels[1].width, 32);
  EXPECT_FLOAT_EQ(p.levels[1].fx, 50.0f);
  // The principal point is the centre of the image on every level.
  EXPECT_FLOAT_EQ(p.levels[1].cx, 15.5f);
  // A linear ramp: gradient 2 and 3 at level 0, 4 and 6 at level 1 (per level pixel).
  EXPECT_FLOAT_EQ(p.levels[0].at(10, 10)[1], 2.0f);
  EXPECT_FLOAT_EQ(p.levels[0].at(10, 10)[2], 3.0f);
  EXPECT_FLOAT_EQ(p.levels[1].at(10, 10)[1], 4.0f);
  EXPECT_FLOAT_EQ(p.levels[1].at(10, 10)[2], 6.0f);
  // Bilinear sampling reproduces the ramp between pixels.
  EXPECT_NEAR(p.levels[0].sample_intensity(10.25f, 20.5f), 2 * 10.25 + 3 * 20.5, 1e-4);
}

}  // namespace
}  // namespace fednav::vision
