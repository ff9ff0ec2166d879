#include <fednav/core/error.hpp>
#include <fednav/io/config_map.hpp>
#include <fednav/sim/calibration_errors.hpp>
#include <fednav/sim/random.hpp>

#include <fmt/format.h>

#include <fstream>
#include <numbers>
#include <vector>

namespace fednav::sim {
namespace {

SE3 perturb(const SE3& T, const CalibrationErrorConfig& c, Rng& rng) {
  const Eigen::Vector3d rotation = c.rotation_sigma * rng.normal3();
  const Eigen::Vector3d translation = c.translation_sigma * rng.normal3();
  return T * SE3(SO3::exp(rotation), translation);
}

std::string section(const char* name, const SE3& truth, double offset, const SE3& nominal) {
  const Eigen::Matrix4d m = truth.matrix();
  std::string pose;
  for (int k = 0; k < 16; ++k) pose += fmt::format("{}{}", m(k / 4, k % 4), k == 15 ? "" : ", ");
  const SE3 error = nominal.inverse() * truth;
  return fmt::format(
      "{}:\n  T_body_sensor: [{}]\n  time_offset: {}  # s\n  rotation_error_deg: {:.4f}\n"
      "  translation_error_m: {:.4f}\n",
      name, pose, offset, error.rotation().log().norm() * 180.0 / std::numbers::pi, error.translation().norm());
}

void read_section(io::ConfigMap map, SE3& T, double& offset) {
  std::vector<double> v;
  map.require("T_body_sensor", v);
  if (v.size() != 16) map.fail("T_body_sensor", fmt::format("expected 16 numbers, got {}", v.size()));
  Eigen::Matrix4d m;
  for (int k = 0; k < 16; ++k) m(k / 4, k % 4) = v[static_cast<std::size_t>(k)];
  T = SE3(m);
  map.require("time_offset", offset);
  double ignored = 0.0;  // derived from T_body_sensor, for the reader's eyes
  map.read("rotation_error_deg", ignored);
  map.read("translation_error_m", ignored);
  map.reject_unknown_keys();
}

}  // namespace

TrueCalibration draw_calibration(const CalibrationErrorConfig& config, const SE3& T_body_camera,
                                 const SE3& T_body_lidar, std::uint64_t seed) {
  TrueCalibration t{T_body_camera, T_body_lidar, 0.0, 0.0};
  if (!config.enabled) return t;
  Rng rng(seed, 505);
  t.T_body_camera = perturb(T_body_camera, config, rng);
  t.T_body_lidar = perturb(T_body_lidar, config, rng);
  t.camera_time_offset = config.camera_time_offset_sigma * rng.normal();
  t.lidar_time_offset = config.lidar_time_offset_sigma * rng.normal();
  return t;
}

void write_true_calibration(const std::string& path, const TrueCalibration& truth, const SE3& T_body_camera,
                            const SE3& T_body_lidar) {
  std::ofstream out(path);
  if (!out) throw FileError(path, "cannot open file for writing");
  out << "# The true calibration of this simulated dataset (sim/calibration_errors.hpp); sensors.yaml\n"
         "# holds the nominal one. Data stamped t were taken at t + time_offset.\n"
      << section("cam0", truth.T_body_camera, truth.camera_time_offset, T_body_camera)
      << section("lidar0", truth.T_body_lidar, truth.lidar_time_offset, T_body_lidar);
  if (!out) throw FileError(path, "write failed");
}

TrueCalibration read_true_calibration(const std::string& path) {
  io::ConfigMap map = io::ConfigMap::load_file(path);
  TrueCalibration t;
  read_section(map.child("cam0"), t.T_body_camera, t.camera_time_offset);
  read_section(map.child("lidar0"), t.T_body_lidar, t.lidar_time_offset);
  map.reject_unknown_keys();
  return t;
}

}  // namespace fednav::sim
