// Whole runs: the same seed gives the same bytes; the dataset reads back; faults take effect.
#include <fednav/core/error.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/io/dataset_writer.hpp>
#include <fednav/io/lidar_bin.hpp>
#include <fednav/io/text_table.hpp>
#include <fednav/sim/simulator.hpp>

#include "support/test_data.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>

namespace fs = std::filesystem;

namespace fednav::sim {
namespace {

SimulationConfig short_run(double seconds) {
  SimulationConfig c;
  c.path = "circle";
  c.duration = seconds;
  return c;
}

std::map<std::string, std::string> folder_bytes(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = io::read_text_file(e.path().string());
  }
  return files;
}

TEST(Simulate, SameSeedSameBytesOtherSeedOtherBytes) {
  const std::string a = test::scratch_dir("sim_seed_a"), b = test::scratch_dir("sim_seed_b"),
                    c = test::scratch_dir("sim_seed_c");
  SimulationConfig config = short_run(1.0);
  (void)simulate(config, a);
  (void)simulate(config, b);
  config.seed = 2;
  (void)simulate(config, c);
  const auto fa = folder_bytes(a), fb = folder_bytes(b), fc = folder_bytes(c);
  ASSERT_EQ(fa.size(), fb.size());
  EXPECT_GT(fa.size(), 40U);  // 31 images, 10 scans, CSVs, sensors.yaml, pictures
  for (const auto& [name, bytes] : fa) {
    ASSERT_TRUE(fb.contains(name)) << name;
    EXPECT_TRUE(bytes == fb.at(name)) << name << " differs between two runs with one seed";
  }
  EXPECT_FALSE(fa.at("imu0/data.csv") == fc.at("imu0/data.csv"));
  EXPECT_TRUE(fa.at("groundtruth/data.csv") == fc.at("groundtruth/data.csv"));
}

TEST(Simulate, DatasetReadsBackAsWritten) {
  const std::string dir = test::scratch_dir("sim_round_trip");
  const SimulationResult r = simulate(short_run(1.2), dir);
  EXPECT_EQ(r.imu, 241U);
  EXPECT_EQ(r.lidar, 12U);
  EXPECT_EQ(r.camera, 37U);
  const io::Dataset d = io::Dataset::open(dir);
  EXPECT_EQ(d.layout(), io::DatasetLayout::fednav);
  ASSERT_TRUE(d.sensors().imu && d.sensors().camera && d.sensors().lidar && d.sensors().mag);
  EXPECT_EQ(d.sensors().camera->width, 640);
  EXPECT_NEAR(d.sensors().lidar->T_body_sensor.translation().z(), 0.45, 1e-12);
  EXPECT_EQ(d.imu().size(), r.imu);
  EXPECT_EQ(d.groundtruth().size(), r.groundtruth);
  EXPECT_EQ(d.lidar_index().size(), r.lidar);
  EXPECT_EQ(d.camera_index().size(), r.camera);
  EXPECT_EQ(d.magnetometer().size(), r.mag);
  EXPECT_TRUE(d.notes().empty());
  // The stream is time-ordered and complete; images and scans load with their sizes.
  io::DatasetStream stream = d.stream();
  double last = -1.0;
  std::size_t imu = 0, scans = 0, frames = 0;
  while (auto m = stream.next()) {
    const double t = std::visit([](const auto& x) { return x.time; }, *m);
    EXPECT_GE(t, last);
    last = t;
    if (const auto* scan = std::get_if<LidarScan>(&*m)) {
      ++scans;
      EXPECT_GT(scan->points.size(), 20000U);
    } else if (const auto* frame = std::get_if<CameraFrame>(&*m)) {
      ++frames;
      EXPECT_EQ(frame->pixels.size(), 640U * 480U);
    } else {
      ++imu;
    }
  }
  EXPECT_EQ(imu, r.imu);
  EXPECT_EQ(scans, r.lidar);
  EXPECT_EQ(frames, r.camera);
  for (const char* picture : {"map.png", "camera.png", "lidar_bev.png"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / "preview" / picture));
}

TEST(Simulate, FaultsRemoveOrBlankMeasurementsButNotGroundTruth) {
  const std::string dir = test::scratch_dir("sim_faults");
  SimulationConfig config = short_run(1.0);
  config.pictures = false;
  config.faults = parse_faults("imu-gap:0.5:0.2,camera-blackout:0.2:0.2,lidar-dropout:0.3:0.3");
  const SimulationResult r = simulate(config, dir);
  EXPECT_EQ(r.imu, 201U - 40U);
  EXPECT_EQ(r.groundtruth, 201U);
  EXPECT_EQ(r.lidar, 10U - 3U);
  const io::Dataset d = io::Dataset::open(dir);
  for (const ImuSample& s : d.imu()) EXPECT_FALSE(s.time >= 0.5 - 1e-9 && s.time < 0.7 - 1e-9) << s.time;
  for (std::size_t i = 0; i < d.camera_index().size(); ++i) {
    const CameraFrame f = d.load_camera_frame(i);
    const bool black = std::all_of(f.pixels.begin(), f.pixels.end(), [](std::uint8_t p) { return p == 0; });
    EXPECT_EQ(black, f.time >= 0.2 - 1e-9 && f.time < 0.4 - 1e-9) << f.time;
  }
}

TEST(Simulate, BadRequestsAreErrors) {
  EXPECT_THROW((void)parse_faults("camera-blackout:60"), Error);
  EXPECT_THROW((void)parse_faults("sun-glare:1:2"), Error);
  EXPECT_THROW((void)parse_faults("imu-gap:1:-2"), Error);
  SimulationConfig config = short_run(1e6);
  EXPECT_THROW((void)simulate(config, test::scratch_dir("sim_too_long")), Error);
  config = short_run(1.0);
  const std::string dir = test::scratch_dir("sim_not_empty");
  io::DatasetWriter(dir + "/x", {}).finish();
  EXPECT_THROW((void)simulate(config, dir), FileError);
}

}  // namespace
}  // namespace fednav::sim
