// Whole runs: the same seed gives the same bytes; the dataset reads back; faults take effect;
// calibration errors the filters are not told: drawn with the configured size, the data made with
// the true values, sensors.yaml given the nominal ones, the true ones kept in truth/.
#include <fednav/core/error.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/io/dataset_writer.hpp>
#include <fednav/io/lidar_bin.hpp>
#include <fednav/io/text_table.hpp>
#include <fednav/sim/calibration_errors.hpp>
#include <fednav/sim/ground_truth.hpp>
#include <fednav/sim/path_yaml.hpp>
#include <fednav/sim/people.hpp>
#include <fednav/sim/simulator.hpp>
#include <fednav/sim/world_yaml.hpp>

#include "support/test_data.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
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

namespace fednav::sim {
namespace {

// Largest difference between the matrices of two poses.
double pose_difference(const SE3& a, const SE3& b) { return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff(); }

TEST(CalibrationErrors, DrawnErrorsHaveTheConfiguredSizeAndVanishWhenOff) {
  const SensorSuite suite = default_sensor_suite();
  const SE3 &camera = suite.camera.T_body_sensor, &lidar = suite.lidar.T_body_sensor;
  const CalibrationErrorConfig config;
  double rotation2 = 0.0, translation2 = 0.0, camera_dt2 = 0.0, lidar_dt2 = 0.0;
  const int seeds = 500;
  for (int seed = 0; seed < seeds; ++seed) {
    const TrueCalibration t = draw_calibration(config, camera, lidar, static_cast<std::uint64_t>(seed));
    for (const auto& [truth, nominal] : {std::pair{t.T_body_camera, camera}, std::pair{t.T_body_lidar, lidar}}) {
      const SE3 error = nominal.inverse() * truth;
      rotation2 += error.rotation().log().squaredNorm();
      translation2 += error.translation().squaredNorm();
    }
    camera_dt2 += t.camera_time_offset * t.camera_time_offset;
    lidar_dt2 += t.lidar_time_offset * t.lidar_time_offset;
  }
  // Per axis σ over 2 sensors × 3 axes × seeds.
  EXPECT_NEAR(std::sqrt(rotation2 / (6 * seeds)), config.rotation_sigma, 0.06 * config.rotation_sigma);
  EXPECT_NEAR(std::sqrt(translation2 / (6 * seeds)), config.translation_sigma, 0.06 * config.translation_sigma);
  EXPECT_NEAR(std::sqrt(camera_dt2 / seeds), config.camera_time_offset_sigma, 0.1 * config.camera_time_offset_sigma);
  EXPECT_NEAR(std::sqrt(lidar_dt2 / seeds), config.lidar_time_offset_sigma, 0.1 * config.lidar_time_offset_sigma);
  CalibrationErrorConfig off = config;
  off.enabled = false;
  const TrueCalibration exact = draw_calibration(off, camera, lidar, 7);
  EXPECT_EQ(pose_difference(exact.T_body_camera, camera), 0.0);
  EXPECT_EQ(pose_difference(exact.T_body_lidar, lidar), 0.0);
  EXPECT_EQ(exact.camera_time_offset, 0.0);
  EXPECT_EQ(exact.lidar_time_offset, 0.0);
}

SimulationConfig lidar_only(bool calibration_errors) {
  SimulationConfig c;
  c.path = "circle";
  c.duration = 0.3;
  c.seed = 5;
  c.pictures = false;
  c.sensors.use_camera = false;
  c.sensors.calibration.enabled = calibration_errors;
  return c;
}

TEST(CalibrationErrors, SensorsYamlHasTheNominalCalibrationAndTruthTheDrawnOne) {
  for (bool on : {true, false}) {
    const std::string dir = test::scratch_dir(on ? "sim_calibration_on" : "sim_calibration_off");
    const SimulationConfig config = lidar_only(on);
    (void)simulate(config, dir);
    const SensorSuite& s = config.sensors;
    const io::Dataset d = io::Dataset::open(dir);
    EXPECT_EQ(pose_difference(d.sensors().lidar->T_body_sensor, s.lidar.T_body_sensor), 0.0);
    const TrueCalibration written = read_true_calibration(dir + "/truth/calibration.yaml");
    const TrueCalibration drawn =
        draw_calibration(s.calibration, s.camera.T_body_sensor, s.lidar.T_body_sensor, config.seed);
    EXPECT_LT(pose_difference(written.T_body_lidar, drawn.T_body_lidar), 1e-15);
    EXPECT_LT(pose_difference(written.T_body_camera, drawn.T_body_camera), 1e-15);
    EXPECT_EQ(written.lidar_time_offset, drawn.lidar_time_offset);
    EXPECT_EQ(written.camera_time_offset, drawn.camera_time_offset);
    const SE3 error = s.lidar.T_body_sensor.inverse() * written.T_body_lidar;
    if (on) {
      EXPECT_GT(error.rotation().log().norm(), 0.01 * s.calibration.rotation_sigma);
      EXPECT_GT(error.translation().norm(), 0.01 * s.calibration.translation_sigma);
      EXPECT_NE(written.camera_time_offset, 0.0);
    } else {
      EXPECT_EQ(pose_difference(written.T_body_lidar, s.lidar.T_body_sensor), 0.0);
      EXPECT_EQ(written.lidar_time_offset, 0.0);
    }
    // The data follow the true extrinsic: the first sweep is the one cast from the true mounting.
    const World world = load_world(config.world);
    const auto caster = make_ray_caster(world);
    const PathSpec path = load_path(config.path);
    const GroundTruth truth(path.route(), path.motion);
    const People people(world, config.people, config.seed);  // the simulator's walkers, seen as it sees them
    LidarSimulator lidar(world, *caster, s.lidar, s.lidar_model, config.seed, &people);
    const LidarScan expected = lidar.scan(
        0.0, [&](Time t) { return truth.at(t + written.lidar_time_offset).T_world_body * written.T_body_lidar; });
    const LidarScan recorded = d.load_lidar_scan(0);
    ASSERT_EQ(recorded.points.size(), expected.points.size());
    for (std::size_t i = 0; i < recorded.points.size(); i += 97) {
      EXPECT_EQ(recorded.points[i].x, expected.points[i].x) << i;
      EXPECT_EQ(recorded.points[i].z, expected.points[i].z) << i;
    }
  }
}

TEST(CalibrationErrors, ABadTruthFileIsAnErrorNamingTheFileAndTheKey) {
  const std::string dir = test::scratch_dir("sim_calibration_bad");
  const std::string file = dir + "/calibration.yaml";
  std::ofstream(file) << "cam0: {T_body_sensor: [1, 0, 0], time_offset: 0}\nlidar0: {}\n";
  try {
    (void)read_true_calibration(file);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("T_body_sensor"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fednav::sim
