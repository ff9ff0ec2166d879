// TUM RGB-D (the real fr3/teddy snippet and synthetic folders) and TUM monoVO folders.
#include <fednav/core/error.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/io/image_png.hpp>

#include "io/dataset_folder_support.hpp"
#include "support/test_data.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace fs = std::filesystem;

namespace fednav::io {
namespace {

using test_support::write_grey_png;
using test_support::write_text;
using ::testing::AllOf;
using ::testing::HasSubstr;

TEST(TumRgbd, ReadsTheRealTeddySnippet) {
  FEDNAV_REQUIRE_SHARED_DATA("vision/tum_fr3_teddy_first200/rgb.txt");
  const Dataset d = Dataset::open(test::shared_data("vision/tum_fr3_teddy_first200"));
  EXPECT_EQ(d.layout(), DatasetLayout::tum_rgbd);
  // rgb.txt lists the full 2409 frames; the 200 present are indexed, the rest noted.
  ASSERT_EQ(d.camera_index().size(), 200U);
  EXPECT_EQ(d.camera_index().front().time, 1341841873.273798);
  EXPECT_EQ(d.camera_index().back().time, 1341841879.970851);
  EXPECT_THAT(d.notes(), ::testing::Contains(HasSubstr("2209 of 2409 listed images are missing")));
  ASSERT_TRUE(d.sensors().camera.has_value());
  const CameraInfo& cam = *d.sensors().camera;  // freiburg 3, from rgb.txt's '# file:' line
  EXPECT_EQ(cam.fx, 535.4);
  EXPECT_EQ(cam.fy, 539.2);
  EXPECT_EQ(cam.cx, 320.1);
  EXPECT_EQ(cam.cy, 247.6);
  EXPECT_EQ(cam.width, 640);
  EXPECT_EQ(cam.height, 480);
  EXPECT_EQ(cam.distortion, (std::array<double, 4>{0, 0, 0, 0}));
  EXPECT_FALSE(d.sensors().imu.has_value());
  EXPECT_FALSE(d.sensors().lidar.has_value());
  // groundtruth.txt: 8080 poses, the first 1341841873.4151 -2.1837 0.6821 1.4854 -0.2651 0.7889 -0.5183 0.1970.
  ASSERT_EQ(d.groundtruth().size(), 8080U);
  const NavState& g = d.groundtruth().front();
  EXPECT_EQ(g.time, 1341841873.4151);
  EXPECT_EQ(g.T_world_body.translation(), Eigen::Vector3d(-2.1837, 0.6821, 1.4854));
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.1970, -0.2651, 0.7889, -0.5183).normalized();
  EXPECT_LT(g.T_world_body.rotation().quaternion().angularDistance(q), 1e-12);
  const CameraFrame frame = d.load_camera_frame(0);
  EXPECT_EQ(frame.width, 640);
  EXPECT_EQ(frame.pixels.size(), 640U * 480U);
}

fs::path write_rgbd(const std::string& name, const std::string& sequence_line) {
  const fs::path dir = test::scratch_dir(name);
  write_text(dir / "rgb.txt",
             "# color images\n" + sequence_line +
                 "# timestamp filename\n"
                 "1305031102.175304 rgb/1305031102.175304.png\n1305031102.211214 rgb/1305031102.211214.png\n");
  write_grey_png(dir / "rgb" / "1305031102.175304.png", 8, 6);
  write_grey_png(dir / "rgb" / "1305031102.211214.png", 8, 6);
  write_text(dir / "groundtruth.txt",
             "# timestamp tx ty tz qx qy qz qw\n1305031102.1 1 2 3 0 0 0 1\n"
             "1305031102.1 1 2 3 0 0 0 1\n1305031102.2 1.5 2 3 0 0 1 0\n");
  return dir;
}

TEST(TumRgbd, Freiburg1DefaultsAndRepeatedGroundTruthStamps) {
  const Dataset d = Dataset::open(write_rgbd("tum_fr1", "# file: 'rgbd_dataset_freiburg1_xyz.bag'\n").string());
  EXPECT_EQ(d.sensors().camera->fx, 525.0);
  EXPECT_EQ(d.sensors().camera->cy, 239.5);
  EXPECT_EQ(d.sensors().camera->width, 8);
  EXPECT_THAT(d.notes(), ::testing::Contains(HasSubstr("ROS default intrinsics")));
  ASSERT_EQ(d.groundtruth().size(), 2U);  // the repeated stamp is kept once
  EXPECT_EQ(d.groundtruth()[1].T_world_body.translation(), Eigen::Vector3d(1.5, 2, 3));
  EXPECT_THAT(d.notes(), ::testing::Contains(HasSubstr("1 poses repeat a timestamp")));
}

TEST(TumRgbd, CameraYamlBesideRgbTxtGivesTheIntrinsics) {
  const fs::path dir = write_rgbd("tum_camera_yaml", "");
  write_text(dir / "camera.yaml",
             "%YAML:1.0\nT_BS:\n  cols: 4\n  rows: 4\n  data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n"
             "rate_hz: 30\nresolution: [8, 6]\ncamera_model: pinhole\nintrinsics: [517.3, 516.5, 318.6, 255.3]\n"
             "distortion_model: radial-tangential\ndistortion_coefficients: [0.2624, -0.9531, -0.0054, 0.0026]\n");
  const Dataset d = Dataset::open(dir.string());
  EXPECT_EQ(d.sensors().camera->fx, 517.3);
  EXPECT_EQ(d.sensors().camera->distortion[1], -0.9531);
}

TEST(TumRgbd, BadInputIsAnErrorNamingTheFile) {
  fs::path dir = write_rgbd("tum_unknown_camera", "");
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<FileError>(
                  AllOf(HasSubstr((dir / "rgb.txt").string()), HasSubstr("cannot tell freiburg 1, 2 or 3"))));
  dir = write_rgbd("tum_backwards", "# file: 'rgbd_dataset_freiburg3_teddy.bag'\n");
  write_text(dir / "rgb.txt", "1305031102.2 rgb/a.png\n1305031102.1 rgb/b.png\n");
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<ParseError>(HasSubstr((dir / "rgb.txt").string() + ":2")));
  dir = write_rgbd("tum_bad_gt", "# file: 'rgbd_dataset_freiburg3_teddy.bag'\n");
  write_text(dir / "groundtruth.txt", "1305031102.1 1 2 3 0 0 0\n");
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<ParseError>(HasSubstr((dir / "groundtruth.txt").string() + ":1")));
}

fs::path write_mono(const std::string& name, const std::string& calibration) {
  const fs::path dir = test::scratch_dir(name);
  write_text(dir / "times.txt", "00000 1000.25 20.0\n00001 1000.30 20.5\n00002 1000.35 21.0\n");
  write_text(dir / "camera.txt", calibration + "\n640 480\ncrop\n640 480\n");
  write_grey_png(dir / "images" / "00000.png", 640, 480);
  write_grey_png(dir / "images" / "00002.png", 640, 480, 7);
  return dir;
}

TEST(TumMono, RoundTripRelativePinhole) {
  const fs::path dir = write_mono("tum_mono_rel", "Pinhole 0.5 0.625 0.5 0.5 0");
  const Dataset d = Dataset::open(dir.string());
  EXPECT_EQ(d.layout(), DatasetLayout::tum_mono);
  ASSERT_EQ(d.camera_index().size(), 2U);  // frame 1 has no image
  EXPECT_EQ(d.camera_index()[1].time, 1000.35);
  const CameraInfo& cam = *d.sensors().camera;
  EXPECT_EQ(cam.fx, 320.0);
  EXPECT_EQ(cam.fy, 300.0);
  EXPECT_EQ(cam.cx, 319.5);  // 0.5 * 640 - 0.5, DSO's pixel-centre convention
  EXPECT_EQ(cam.cy, 239.5);
  EXPECT_EQ(cam.width, 640);
  EXPECT_EQ(d.load_camera_frame(1).pixels[0], 7);
  EXPECT_DOUBLE_EQ(d.load_camera_frame(1).exposure, 0.021);  // times.txt's third column, ms
  EXPECT_TRUE(cam.inverse_response.empty());
  EXPECT_TRUE(cam.vignette.empty());
  EXPECT_THAT(d.notes(), ::testing::Contains(HasSubstr("1 frames of times.txt have no image")));
}

TEST(TumMono, AbsoluteRadTan) {
  const Dataset d =
      Dataset::open(write_mono("tum_mono_radtan", "RadTan 400 401 320 240 -0.2 0.05 0.001 -0.002").string());
  const CameraInfo& cam = *d.sensors().camera;
  EXPECT_EQ(cam.fx, 400.0);
  EXPECT_EQ(cam.cy, 240.0);
  EXPECT_EQ(cam.distortion, (std::array<double, 4>{-0.2, 0.05, 0.001, -0.002}));
}

TEST(TumMono, BadInputIsAnErrorNamingTheFile) {
  fs::path dir = write_mono("tum_mono_fov", "0.535 0.669 0.493 0.500 0.897");
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<ParseError>(
                  AllOf(HasSubstr((dir / "camera.txt").string() + ":1"), HasSubstr("is not read"))));
  dir = write_mono("tum_mono_backwards", "Pinhole 0.5 0.625 0.5 0.5 0");
  write_text(dir / "times.txt", "00000 1000.25 20.0\n00001 1000.20 20.5\n");
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<ParseError>(HasSubstr((dir / "times.txt").string() + ":2")));
  dir = write_mono("tum_mono_jpeg", "Pinhole 0.5 0.625 0.5 0.5 0");
  fs::remove_all(dir / "images");
  write_text(dir / "images" / "00000.jpg", "not read");
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<FileError>(AllOf(HasSubstr((dir / "images").string()), HasSubstr("JPEG"))));
  dir = write_mono("tum_mono_no_time", "Pinhole 0.5 0.625 0.5 0.5 0");
  write_grey_png(dir / "images" / "00007.png", 4, 4);
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<FileError>(HasSubstr("has no time for image")));
}

// G⁻¹(I) = I² (a gamma-like response), 256 values over `lines` lines.
std::string square_response(int count = 256) {
  std::string text;
  for (int i = 0; i < count; ++i) text += std::to_string(i * i) + (i % 16 == 15 ? "\n" : " ");
  return text + "\n";
}

void write_vignette(const fs::path& path, int w, int h) {
  Image8 image{w, h, 1, {}};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) image.pixels.push_back(static_cast<std::uint8_t>(x == w / 2 && y == h / 2 ? 200 : 100));
  write_png(path.string(), image);
}

TEST(TumMono, ReadsThePhotometricCalibration) {
  const fs::path dir = write_mono("tum_mono_pcalib", "Pinhole 0.5 0.625 0.5 0.5 0");
  write_text(dir / "pcalib.txt", square_response());
  write_vignette(dir / "vignette.png", 640, 480);
  const Dataset d = Dataset::open(dir.string());
  const CameraInfo& cam = *d.sensors().camera;
  ASSERT_EQ(cam.inverse_response.size(), 256U);
  EXPECT_EQ(cam.inverse_response[16], 256.0);
  EXPECT_EQ(cam.inverse_response[255], 255.0 * 255.0);
  ASSERT_EQ(cam.vignette.size(), 640U * 480U);
  EXPECT_FLOAT_EQ(cam.vignette[240 * 640 + 320], 1.0f);  // scaled to a maximum of 1
  EXPECT_FLOAT_EQ(cam.vignette[0], 0.5f);
  EXPECT_DOUBLE_EQ(d.load_camera_frame(0).exposure, 0.020);
}

TEST(TumMono, BadPhotometricCalibrationIsAnErrorNamingTheFile) {
  fs::path dir = write_mono("tum_mono_pcalib_short", "Pinhole 0.5 0.625 0.5 0.5 0");
  write_text(dir / "pcalib.txt", square_response(255));
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<FileError>(
                  AllOf(HasSubstr((dir / "pcalib.txt").string()), HasSubstr("255 values, expected 256"))));
  dir = write_mono("tum_mono_pcalib_down", "Pinhole 0.5 0.625 0.5 0.5 0");
  std::string response = square_response();
  response.replace(response.find(" 9 "), 3, " 1 ");  // G⁻¹(3) = 1 < G⁻¹(2) = 4
  write_text(dir / "pcalib.txt", response);
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<FileError>(
                  AllOf(HasSubstr((dir / "pcalib.txt").string()), HasSubstr("not monotonic: value 3"))));
  dir = write_mono("tum_mono_vignette_size", "Pinhole 0.5 0.625 0.5 0.5 0");
  write_vignette(dir / "vignette.png", 320, 240);
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<FileError>(
                  AllOf(HasSubstr((dir / "vignette.png").string()), HasSubstr("is 320x240, the images are 640x480"))));
  dir = write_mono("tum_mono_vignette_broken", "Pinhole 0.5 0.625 0.5 0.5 0");
  write_text(dir / "vignette.png", "not a PNG");
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<FileError>(HasSubstr((dir / "vignette.png").string())));
  for (const char* exposure : {"0", "-3"}) {
    dir = write_mono("tum_mono_exposure", "Pinhole 0.5 0.625 0.5 0.5 0");
    write_text(dir / "times.txt", std::string("00000 1000.25 20.0\n00002 1000.35 ") + exposure + "\n");
    EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
                ::testing::ThrowsMessage<ParseError>(
                    AllOf(HasSubstr((dir / "times.txt").string() + ":2"), HasSubstr("is not a positive number"))))
        << exposure;
  }
  dir = write_mono("tum_mono_exposure_nan", "Pinhole 0.5 0.625 0.5 0.5 0");
  write_text(dir / "times.txt", "00000 1000.25 20.0\n00002 1000.35 nan\n");
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<ParseError>(HasSubstr((dir / "times.txt").string() + ":2")));
  dir = write_mono("tum_mono_same_time", "Pinhole 0.5 0.625 0.5 0.5 0");
  write_text(dir / "times.txt", "00000 1000.25 20.0\n00002 1000.25 20.0\n");
  EXPECT_THAT([&] { (void)Dataset::open(dir.string()); },
              ::testing::ThrowsMessage<ParseError>(HasSubstr((dir / "times.txt").string() + ":2")));
}

}  // namespace
}  // namespace fednav::io
