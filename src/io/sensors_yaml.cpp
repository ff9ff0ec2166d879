#include <fednav/core/error.hpp>
#include <fednav/io/config_map.hpp>
#include <fednav/io/sensors_yaml.hpp>
#include <fednav/io/text_table.hpp>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <vector>

namespace fednav::io {
namespace {

// A 4x4 row-major homogeneous matrix → SE3, checked for a rigid motion.
SE3 pose_from_numbers(const ConfigMap& map, const std::string& key, const std::vector<double>& v) {
  if (v.size() != 16) map.fail(key, "expected 16 numbers (4x4 row-major), got " + std::to_string(v.size()));
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = v[static_cast<std::size_t>(4 * r + c)];
  if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) map.fail(key, "last row is not [0, 0, 0, 1]");
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-3 || R.determinant() < 0.0) {
    map.fail(key, "the rotation block is not a rotation");
  }
  return SE3(T);
}

SE3 read_pose(ConfigMap& map, const std::string& key) {
  std::vector<double> v;
  map.require(key, v);
  return pose_from_numbers(map, key, v);
}

// EuRoC writes `T_BS: {cols: 4, rows: 4, data: [16 numbers]}`.
SE3 read_euroc_pose(ConfigMap& map) {
  if (!map.has("T_BS")) return SE3();
  ConfigMap t = map.child("T_BS");
  std::vector<double> v;
  t.require("data", v);
  return pose_from_numbers(t, "data", v);
}

// OpenCV-style files start with "%YAML:1.0", which YAML 1.2 parsers refuse: drop that line.
ConfigMap load_euroc_yaml(const std::string& path) {
  std::string text = read_text_file(path);
  if (text.rfind("%YAML:", 0) == 0) text = text.substr(std::min(text.find('\n'), text.size()));
  return ConfigMap::parse(text, path);
}

void positive(const ConfigMap& map, const std::string& key, double value) {
  if (!(value > 0.0)) map.fail(key, "must be positive, got " + fmt::format("{}", value));
}

std::string pose_text(const SE3& T) {
  const Eigen::Matrix4d m = T.matrix();
  std::string s = "[";
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) s += fmt::format("{}{}", m(r, c), (r == 3 && c == 3) ? "]" : ", ");
  return s;
}

// Shortest text that reads back to the same double.
std::string num(double v) { return fmt::format("{}", v); }

/// The rate and mounting every sensor section starts with.
template <typename Info>
void read_rate_and_mounting(ConfigMap& m, Info& info) {
  m.require("rate_hz", info.rate_hz);
  positive(m, "rate_hz", info.rate_hz);
  info.T_body_sensor = read_pose(m, "T_body_sensor");
}

ImuInfo read_imu(ConfigMap m) {
  ImuInfo i;
  read_rate_and_mounting(m, i);
  m.read("model", i.model);
  m.read("gravity", i.gravity);
  m.read("gyroscope_noise_density", i.gyroscope_noise_density);
  m.read("gyroscope_random_walk", i.gyroscope_random_walk);
  m.read("gyroscope_bias_instability", i.gyroscope_bias_instability);
  m.read("accelerometer_noise_density", i.accelerometer_noise_density);
  m.read("accelerometer_random_walk", i.accelerometer_random_walk);
  m.read("accelerometer_bias_instability", i.accelerometer_bias_instability);
  m.reject_unknown_keys();
  return i;
}

MagInfo read_mag(ConfigMap m) {
  MagInfo i;
  read_rate_and_mounting(m, i);
  m.read("noise_sigma", i.noise_sigma);
  m.reject_unknown_keys();
  return i;
}

CameraInfo read_camera(ConfigMap m) {
  CameraInfo c;
  read_rate_and_mounting(m, c);
  std::vector<double> v;
  m.require("resolution", v);
  if (v.size() != 2 || v[0] < 1 || v[1] < 1) m.fail("resolution", "expected [width, height] in pixels");
  c.width = static_cast<int>(v[0]);
  c.height = static_cast<int>(v[1]);
  m.require("intrinsics", v);
  if (v.size() != 4 || v[0] <= 0 || v[1] <= 0) m.fail("intrinsics", "expected [fx, fy, cx, cy] with fx, fy > 0");
  c.fx = v[0], c.fy = v[1], c.cx = v[2], c.cy = v[3];
  std::string model = "radial-tangential";
  m.read("distortion_model", model);
  if (model != "radial-tangential")
    m.fail("distortion_model", "only radial-tangential is supported, got '" + model + "'");
  if (m.has("distortion_coefficients")) {
    m.read("distortion_coefficients", v);
    if (v.size() != 4) m.fail("distortion_coefficients", "expected [k1, k2, p1, p2]");
    for (std::size_t k = 0; k < 4; ++k) c.distortion[k] = v[k];
  }
  m.read("line_delay", c.line_delay);
  m.reject_unknown_keys();
  return c;
}

LidarInfo read_lidar(ConfigMap m) {
  LidarInfo l;
  read_rate_and_mounting(m, l);
  m.read("beams", l.beams);
  if (l.beams < 1) m.fail("beams", "must be at least 1");
  m.read("elevation_min_deg", l.elevation_min_deg);
  m.read("elevation_max_deg", l.elevation_max_deg);
  m.read("azimuth_step_deg", l.azimuth_step_deg);
  positive(m, "azimuth_step_deg", l.azimuth_step_deg);
  m.read("min_range", l.min_range);
  m.read("max_range", l.max_range);
  positive(m, "max_range", l.max_range);
  m.read("range_noise_sigma", l.range_noise_sigma);
  m.reject_unknown_keys();
  return l;
}

/// A sensor known only by its mounting (odometry0, gnss0).
MountingInfo read_mounting(ConfigMap m) {
  MountingInfo info{read_pose(m, "T_body_sensor")};
  m.reject_unknown_keys();
  return info;
}

}  // namespace

SensorsInfo read_sensors_yaml(const std::string& path) {
  ConfigMap top = ConfigMap::load_file(path);
  SensorsInfo s;
  if (top.has("imu0")) s.imu = read_imu(top.child("imu0"));
  if (top.has("mag0")) s.mag = read_mag(top.child("mag0"));
  if (top.has("cam0")) s.camera = read_camera(top.child("cam0"));
  if (top.has("lidar0")) s.lidar = read_lidar(top.child("lidar0"));
  if (top.has("odometry0")) s.odometry = read_mounting(top.child("odometry0"));
  if (top.has("gnss0")) s.gnss = read_mounting(top.child("gnss0"));
  top.reject_unknown_keys();
  return s;
}

void write_sensors_yaml(const std::string& path, const SensorsInfo& s) {
  std::ofstream out(path);
  if (!out) throw FileError(path, "cannot open file for writing");
  out << "# fednav dataset sensors: T_body_sensor takes points from the sensor frame to the body frame\n"
         "# (4x4 row-major); noise densities are continuous-time (Kalibr / EuRoC convention).\n";
  if (s.imu) {
    const ImuInfo& i = *s.imu;
    out << "imu0:\n  rate_hz: " << num(i.rate_hz) << "\n  T_body_sensor: " << pose_text(i.T_body_sensor)
        << "\n  model: \"" << i.model << "\"\n  gravity: " << num(i.gravity)
        << "\n  gyroscope_noise_density: " << num(i.gyroscope_noise_density)
        << "       # rad/s/sqrt(Hz)\n  gyroscope_random_walk: " << num(i.gyroscope_random_walk)
        << "       # rad/s^2/sqrt(Hz)\n  gyroscope_bias_instability: " << num(i.gyroscope_bias_instability)
        << "  # rad/s\n  accelerometer_noise_density: " << num(i.accelerometer_noise_density)
        << "   # m/s^2/sqrt(Hz)\n  accelerometer_random_walk: " << num(i.accelerometer_random_walk)
        << "   # m/s^3/sqrt(Hz)\n  accelerometer_bias_instability: " << num(i.accelerometer_bias_instability)
        << "  # m/s^2\n";
  }
  if (s.mag) {
    out << "mag0:\n  rate_hz: " << num(s.mag->rate_hz) << "\n  T_body_sensor: " << pose_text(s.mag->T_body_sensor)
        << "\n  noise_sigma: " << num(s.mag->noise_sigma) << "  # uT\n";
  }
  if (s.camera) {
    const CameraInfo& c = *s.camera;
    out << "cam0:\n  rate_hz: " << num(c.rate_hz) << "\n  T_body_sensor: " << pose_text(c.T_body_sensor)
        << "\n  resolution: [" << c.width << ", " << c.height << "]\n  intrinsics: [" << num(c.fx) << ", " << num(c.fy)
        << ", " << num(c.cx) << ", " << num(c.cy)
        << "]  # fx, fy, cx, cy\n  distortion_model: radial-tangential\n  distortion_coefficients: ["
        << num(c.distortion[0]) << ", " << num(c.distortion[1]) << ", " << num(c.distortion[2]) << ", "
        << num(c.distortion[3]) << "]  # k1, k2, p1, p2\n  line_delay: " << num(c.line_delay) << "  # s per row\n";
  }
  if (s.lidar) {
    const LidarInfo& l = *s.lidar;
    out << "lidar0:\n  rate_hz: " << num(l.rate_hz) << "\n  T_body_sensor: " << pose_text(l.T_body_sensor)
        << "\n  beams: " << l.beams << "\n  elevation_min_deg: " << num(l.elevation_min_deg)
        << "\n  elevation_max_deg: " << num(l.elevation_max_deg) << "\n  azimuth_step_deg: " << num(l.azimuth_step_deg)
        << "\n  min_range: " << num(l.min_range) << "\n  max_range: " << num(l.max_range)
        << "\n  range_noise_sigma: " << num(l.range_noise_sigma) << "\n";
  }
  if (s.odometry) out << "odometry0:\n  T_body_sensor: " << pose_text(s.odometry->T_body_sensor) << "\n";
  if (s.gnss) out << "gnss0:\n  T_body_sensor: " << pose_text(s.gnss->T_body_sensor) << "\n";
  if (!out) throw FileError(path, "write error");
}

ImuInfo read_euroc_imu_yaml(const std::string& path) {
  ConfigMap m = load_euroc_yaml(path);
  ImuInfo i;
  i.T_body_sensor = read_euroc_pose(m);
  m.read("rate_hz", i.rate_hz);
  m.read("gyroscope_noise_density", i.gyroscope_noise_density);
  m.read("gyroscope_random_walk", i.gyroscope_random_walk);
  m.read("accelerometer_noise_density", i.accelerometer_noise_density);
  m.read("accelerometer_random_walk", i.accelerometer_random_walk);
  m.read("comment", i.model);
  return i;
}

CameraInfo read_euroc_camera_yaml(const std::string& path) {
  ConfigMap m = load_euroc_yaml(path);
  CameraInfo c;
  c.T_body_sensor = read_euroc_pose(m);
  m.read("rate_hz", c.rate_hz);
  std::vector<double> v;
  m.require("resolution", v);
  if (v.size() != 2) m.fail("resolution", "expected [width, height]");
  c.width = static_cast<int>(v[0]);
  c.height = static_cast<int>(v[1]);
  m.require("intrinsics", v);
  if (v.size() != 4) m.fail("intrinsics", "expected [fu, fv, cu, cv]");
  c.fx = v[0], c.fy = v[1], c.cx = v[2], c.cy = v[3];
  if (m.has("distortion_coefficients")) {
    m.read("distortion_coefficients", v);
    if (v.size() != 4) m.fail("distortion_coefficients", "expected [k1, k2, p1, p2]");
    for (std::size_t k = 0; k < 4; ++k) c.distortion[k] = v[k];
  }
  return c;
}

}  // namespace fednav::io
