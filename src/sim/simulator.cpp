#include <fednav/core/error.hpp>
#include <fednav/io/dataset_writer.hpp>
#include <fednav/io/image_png.hpp>
#include <fednav/sim/ground_truth.hpp>
#include <fednav/sim/path_yaml.hpp>
#include <fednav/sim/pictures.hpp>
#include <fednav/sim/simulator.hpp>
#include <fednav/sim/world_yaml.hpp>

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;

namespace fednav::sim {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// An existing non-empty folder is reused only when it is a dataset (its sensor folders are cleared).
void prepare_output(const std::string& out) {
  const fs::path root(out);
  if (fs::exists(root) && !fs::is_directory(root)) throw FileError(out, "exists and is not a folder");
  if (fs::exists(root) && !fs::is_empty(root)) {
    if (!fs::exists(root / "sensors.yaml"))
      throw FileError(out, "folder is not empty and not a dataset; refusing to write into it");
    for (const char* sub : {"imu0", "mag0", "cam0", "lidar0", "groundtruth", "preview", "truth"})
      fs::remove_all(root / sub);
  }
}

// Sample count of a sensor at `rate` over [0, duration] (sample k at k / rate).
std::size_t samples(double rate, double duration) {
  return duration < 0.0 ? 0 : static_cast<std::size_t>(std::floor(duration * rate + 1e-9)) + 1;
}

// The simulated span: the whole path, or the requested part of it.
double simulated_duration(const SimulationConfig& config, const PathSpec& path, const GroundTruth& truth) {
  if (!config.duration) return truth.duration();
  if (!(*config.duration > 0.0)) throw Error(fmt::format("--duration: must be positive, got {}", *config.duration));
  if (*config.duration > truth.duration() + 1e-9) {
    throw Error(fmt::format("--duration {:.1f} s: path '{}' lasts only {:.1f} s", *config.duration, path.name,
                            truth.duration()));
  }
  return *config.duration;
}

// The world pose of a sensor mounted at T_body_sensor whose data stamped t are taken at t + offset.
std::function<SE3(Time)> sensor_pose(const GroundTruth& truth, const SE3& T_body_sensor, double offset) {
  return [&truth, T_body_sensor, offset](Time t) { return truth.at(t + offset).T_world_body * T_body_sensor; };
}

// Reports the share of the sensor work done: a LiDAR scan counts 1, a camera frame 3.
struct Progress {
  const std::function<void(double)>& report;
  double work = 1.0;
  double done = 0.0;
  void step(double amount) {
    if (report) report((done += amount) / work);
  }
};

// IMU, magnetometer and ground truth at the IMU rate; returns the path's trace (every 10th pose)
// for the preview map.
std::vector<Eigen::Vector2d> write_inertial(const SimulationConfig& config, const GroundTruth& truth, double duration,
                                            io::DatasetWriter& writer) {
  const SensorSuite& s = config.sensors;
  ImuSimulator imu(s.imu, config.seed);
  MagSimulator mag(s.mag, config.seed);
  const std::size_t n_imu = samples(s.imu.rate_hz, duration);
  std::vector<Eigen::Vector2d> trace;
  for (std::size_t k = 0; k < n_imu; ++k) {
    const NavState state = truth.at(static_cast<double>(k) / s.imu.rate_hz);
    writer.add_groundtruth(state);
    if (k % 10 == 0) trace.push_back(state.T_world_body.translation().head<2>());
    const ImuSample sample = imu.measure(state);  // the error processes run on through a gap
    if (s.use_imu && !fault_active(config.faults, FaultKind::imu_gap, state.time)) writer.add_imu(sample);
  }
  if (s.use_mag) {
    for (std::size_t k = 0; k < samples(s.mag.rate_hz, duration); ++k) {
      const MagnetometerSample m = mag.measure(truth.at(static_cast<double>(k) / s.mag.rate_hz));
      if (!fault_active(config.faults, FaultKind::imu_gap, m.time)) writer.add_magnetometer(m);
    }
  }
  return trace;
}

// `n` LiDAR scans (those in a dropout are not written); returns the middle one for the preview.
LidarScan write_lidar(const SimulationConfig& config, const World& world, const RayCaster& caster,
                      const GroundTruth& truth, const TrueCalibration& calibration, std::size_t n,
                      io::DatasetWriter& writer, Progress& progress) {
  const SensorSuite& s = config.sensors;
  const People people(world, config.people, config.seed);
  LidarSimulator lidar(world, caster, s.lidar, s.lidar_model, config.seed, &people);
  const auto pose = sensor_pose(truth, calibration.T_body_lidar, calibration.lidar_time_offset);
  LidarScan preview;
  for (std::size_t k = 0; k < n; ++k) {
    const Time t = static_cast<double>(k) / s.lidar.rate_hz;
    progress.step(1.0);
    if (fault_active(config.faults, FaultKind::lidar_dropout, t)) continue;
    LidarScan scan = lidar.scan(t, pose);
    writer.add_lidar_scan(scan);
    if (k == n / 2) preview = std::move(scan);
  }
  return preview;
}

// `n` camera frames, black in a blackout and repeated in a freeze; returns the middle one.
CameraFrame write_camera(const SimulationConfig& config, const World& world, const RayCaster& caster,
                         const GroundTruth& truth, const TrueCalibration& calibration, std::size_t n,
                         io::DatasetWriter& writer, Progress& progress) {
  const SensorSuite& s = config.sensors;
  const TextureBank textures(world, config.seed);
  CameraRenderer renderer(world, caster, textures, s.camera, s.render, config.seed);
  const auto pose = sensor_pose(truth, calibration.T_body_camera, calibration.camera_time_offset);
  CameraFrame last_good, preview;
  for (std::size_t k = 0; k < n; ++k) {
    const Time t = static_cast<double>(k) / s.camera.rate_hz;
    progress.step(3.0);
    CameraFrame frame;
    if (fault_active(config.faults, FaultKind::camera_blackout, t)) {
      frame = CameraFrame{t, s.camera.width, s.camera.height,
                          std::vector<std::uint8_t>(static_cast<std::size_t>(s.camera.width) * s.camera.height, 0)};
    } else if (fault_active(config.faults, FaultKind::camera_freeze, t) && !last_good.pixels.empty()) {
      frame = last_good;
      frame.time = t;
    } else {
      frame = renderer.render(t, pose);
      last_good = frame;
    }
    writer.add_camera_frame(frame);
    if (k == n / 2) preview = frame;
  }
  return preview;
}

// OUT/preview/: the map with the path, the middle camera frame and LiDAR scan (bird's eye view).
void write_previews(const std::string& out_dir, const World& world, const std::vector<Eigen::Vector2d>& trace,
                    const CameraFrame& frame, const LidarScan& scan) {
  const fs::path preview = fs::path(out_dir) / "preview";
  fs::create_directories(preview);
  io::write_png((preview / "map.png").string(), render_map(world, trace), false);
  if (!frame.pixels.empty()) {
    io::write_png((preview / "camera.png").string(), io::Image8{frame.width, frame.height, 1, frame.pixels}, false);
  }
  if (!scan.points.empty()) io::write_png((preview / "lidar_bev.png").string(), render_scan_bev(scan), false);
}

}  // namespace

SimulationResult simulate(const SimulationConfig& config, const std::string& out_dir,
                          const std::function<void(double)>& progress) {
  const auto t_start = Clock::now();
  const World world = load_world(config.world);
  const auto caster = make_ray_caster(world);
  const PathSpec path = load_path(config.path);
  const GroundTruth truth(path.route(), path.motion);
  check_path_in_world(path, truth, world, *caster);
  const double duration = simulated_duration(config, path, truth);
  prepare_output(out_dir);
  const SensorSuite& s = config.sensors;
  io::DatasetWriter writer(out_dir, describe(s));
  SimulationResult result;
  result.out = out_dir;
  result.duration = duration;
  const TrueCalibration calibration =
      draw_calibration(s.calibration, s.camera.T_body_sensor, s.lidar.T_body_sensor, config.seed);
  fs::create_directories(fs::path(out_dir) / "truth");
  write_true_calibration((fs::path(out_dir) / "truth" / "calibration.yaml").string(), calibration,
                         s.camera.T_body_sensor, s.lidar.T_body_sensor);
  auto t0 = Clock::now();
  const std::vector<Eigen::Vector2d> trace = write_inertial(config, truth, duration, writer);
  result.seconds_imu = since(t0);
  const std::size_t n_lidar = s.use_lidar ? samples(s.lidar.rate_hz, duration - 1.0 / s.lidar.rate_hz) : 0;
  const std::size_t n_camera = s.use_camera ? samples(s.camera.rate_hz, duration) : 0;
  Progress steps{progress, static_cast<double>(n_lidar) + 3.0 * static_cast<double>(n_camera) + 1.0};
  LidarScan preview_scan;
  if (n_lidar > 0) {
    t0 = Clock::now();
    preview_scan = write_lidar(config, world, *caster, truth, calibration, n_lidar, writer, steps);
    result.seconds_lidar = since(t0);
  }
  CameraFrame preview_frame;
  if (n_camera > 0) {
    t0 = Clock::now();
    preview_frame = write_camera(config, world, *caster, truth, calibration, n_camera, writer, steps);
    result.seconds_camera = since(t0);
  }
  writer.finish();
  if (config.pictures) write_previews(out_dir, world, trace, preview_frame, preview_scan);
  result.imu = writer.imu_count();
  result.mag = writer.magnetometer_count();
  result.lidar = writer.lidar_count();
  result.camera = writer.camera_count();
  result.groundtruth = samples(s.imu.rate_hz, duration);
  result.seconds_total = since(t_start);
  if (progress) progress(1.0);
  return result;
}

}  // namespace fednav::sim
