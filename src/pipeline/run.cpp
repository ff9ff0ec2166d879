#include <fednav/core/error.hpp>
#include <fednav/eval/statistics.hpp>
#include <fednav/fusion/main_filter.hpp>
#include <fednav/io/trajectory_io.hpp>
#include <fednav/pipeline/config_yaml.hpp>
#include <fednav/pipeline/initial_state.hpp>
#include <fednav/pipeline/run.hpp>

#include "config_json.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>

namespace fednav::pipeline {
namespace {

fusion::MainFilterMode filter_mode(Method method, const RunConfig& config) {
  switch (method) {
    case Method::kFederated:
    case Method::kFederatedPaper:
      return fusion::parse_main_filter_mode(config.federated_mode);
    case Method::kFederatedAdaptive:
      return fusion::MainFilterMode::kAdaptive;
    case Method::kCentralized:
      return fusion::MainFilterMode::kCentralized;
    case Method::kOdometryGnssIns:
      return fusion::MainFilterMode::kHybrid;
    default:
      return fusion::MainFilterMode::kClassic;  // classic, and lidar-ins (one sub-filter: β = 1)
  }
}

}  // namespace

void apply_imu_info(const io::ImuInfo& imu, fusion::NavigatorConfig& config) {
  config.strapdown.nominal_period = 1.0 / imu.rate_hz;
  config.strapdown.frame.gravity_constant = imu.gravity;
  if (imu.gyroscope_noise_density > 0.0) config.imu_noise.gyro_noise_density = imu.gyroscope_noise_density;
  if (imu.accelerometer_noise_density > 0.0) config.imu_noise.accel_noise_density = imu.accelerometer_noise_density;
  if (imu.gyroscope_random_walk > 0.0) config.imu_noise.gyro_bias_random_walk = imu.gyroscope_random_walk;
  if (imu.accelerometer_random_walk > 0.0) config.imu_noise.accel_bias_random_walk = imu.accelerometer_random_walk;
}

namespace {

// Seconds of recording: the IMU's span, else the longest span of the scans or images.
double dataset_duration(const io::Dataset& dataset) {
  const io::SampleSeries<ImuSample>& imu = dataset.imu_series();
  if (imu.size() >= 2) return imu.last_time() - imu.first_time();
  double span = 0.0;
  for (const auto* index : {&dataset.lidar_index(), &dataset.camera_index()})
    if (index->size() >= 2) span = std::max(span, index->back().time - index->front().time);
  return span;
}

// One method in the making: its navigator and what it records.
struct MethodState {
  MethodRun run;
  std::unique_ptr<Navigator> navigator;
  double output_rate = 20.0;
};

void record(Trajectory& trajectory, const NavigatorOutput& out, double rate) {
  if (!trajectory.empty() && out.time - trajectory.times().back() < 1.0 / rate - 1e-9) return;
  if (!trajectory.empty() && !(out.time > trajectory.times().back())) return;
  if (!out.state.T_world_body.translation().allFinite()) return;
  trajectory.push_back(out.time, out.state.T_world_body);
}

// The counters of every sub-filter a method ran, and the odometry and GNSS estimates.
std::string filter_note(const fusion::FederatedNavigator& f, const NavigatorStats& st) {
  const fusion::NavigatorConfig& c = f.config();
  std::string note = fmt::format("mode {}", fusion::to_string(c.mode));
  const std::array<bool, fusion::kSubFilterCount> used{c.use_lidar, c.use_visual, c.use_odometry, c.use_gnss};
  for (fusion::SubFilterKind kind : fusion::kSubFilterKinds) {
    const std::size_t i = fusion::index(kind);
    if (!used[i]) continue;
    note += fmt::format("; {} fixes used {}/{}, excluded {}", fusion::to_string(kind), f.stats().updates[i],
                        f.stats().fixes[i], st.excluded_fixes[i]);
  }
  if (c.use_visual) note += fmt::format("; scale error {:.3f}", f.scale_error());
  if (c.use_odometry) {
    note += fmt::format("; odometer scale error {:.4f}, mounting yaw {:.2f} deg", f.odometry_scale_error(),
                        f.odometry_mounting_yaw() * 180.0 / 3.141592653589793);
  }
  if (c.use_gnss) {
    note += st.gnss_frame_yaw ? fmt::format("; GNSS frame yaw {:.2f} + {:.2f} deg ({} fixes held for it)",
                                            *st.gnss_frame_yaw * 180.0 / 3.141592653589793,
                                            f.gnss_frame_yaw() * 180.0 / 3.141592653589793, st.gnss_held)
                              : std::string("; GNSS frame never tied");
  }
  if (f.stats().attitude_updates > 0) note += fmt::format("; IMU orientation fixes {}", f.stats().attitude_updates);
  return note;
}

std::string method_note(const MethodState& m) {
  const NavigatorStats& st = m.navigator->stats();
  const NavigatorConfig& c = m.navigator->config();
  std::string note;
  auto add = [&note](const std::string& part) { note += (note.empty() ? "" : "; ") + part; };
  const fusion::FederatedNavigator* f = m.navigator->filter();
  if (f && !c.use_lidar && !c.use_camera && !c.use_odometry && !c.use_gnss) {
    add("free inertial from the start, no aiding");
  } else if (f && !c.use_odometry && !c.use_gnss) {
    const std::size_t lidar = fusion::index(fusion::SubFilterKind::kLidar);
    const std::size_t vo = fusion::index(fusion::SubFilterKind::kVisual);
    add(fmt::format("mode {}; fixes used LiDAR {}/{}, VO {}/{}; excluded by fault detection LiDAR {}, VO {}",
                    fusion::to_string(f->config().mode), f->stats().updates[lidar], f->stats().fixes[lidar],
                    f->stats().updates[vo], f->stats().fixes[vo], st.excluded_fixes[lidar], st.excluded_fixes[vo]));
    if (c.use_camera) add(fmt::format("scale error {:.3f}", f->scale_error()));
  } else if (f) {
    add(filter_note(*f, st));
  }
  if (c.use_lidar && c.lidar.mode == lidar::OdometryMode::kPaper) {
    add(fmt::format("LiDAR (paper's Fig. 2, scan to keyframe): {} scans by the final ICP alone, {} not registered",
                    st.lidar_icp_only, st.lidar_failures));
  } else if (c.use_lidar) {
    add(fmt::format("LiDAR: {} scans re-localised, {} not registered", st.lidar_relocalisations, st.lidar_failures));
  }
  if (c.use_camera) {
    const auto scale = m.navigator->visual_scale();
    add(fmt::format("{} VO: {} of {} frames tracked, {} segments, scale {}",
                    c.visual_odometry == VisualOdometryKind::kOrb ? "orb" : "direct", st.visual_tracked,
                    st.visual_frames, st.visual_segments,
                    scale ? fmt::format("{:.4g} m per unit", *scale) : "unknown"));
  }
  return note;
}

MethodRun skipped(Method method, const std::string& why) {
  MethodRun r;
  r.method = method;
  r.note = "skipped: " + why;
  return r;
}

// The IMU samples after the static alignment's window go to the navigators (the INS starts at its
// end); scans and images from the recording's start, so the front ends start with the robot
// standing at the known start pose (the LiDAR map from the still scans, the VO initialising).
// Hands one measurement to every navigator that takes its sensor.
bool wants(const NavigatorConfig& c, Sensor sensor) {
  switch (sensor) {
    case Sensor::kImu:
      return c.use_imu;
    case Sensor::kLidar:
      return c.use_lidar;
    case Sensor::kCamera:
      return c.use_camera;
    case Sensor::kOdometry:
      return c.use_odometry;
    case Sensor::kGnss:
      return c.use_gnss;
  }
  return false;
}

template <typename M>
void feed(std::vector<MethodState>& methods, const M& measurement, Sensor sensor) {
  for (MethodState& m : methods) {
    if (wants(m.navigator->config(), sensor)) (void)m.navigator->add(M(measurement));
  }
}

// One series outside DatasetStream, read ahead by one sample.
template <class T>
struct SideSeries {
  std::unique_ptr<io::SampleReader<T>> reader;
  std::optional<T> next;
  explicit SideSeries(const io::SampleSeries<T>& series) : reader(series.reader()), next(reader->next()) {}

  // Feeds the samples stamped after `start` and up to `t`.
  void feed_until(std::vector<MethodState>& methods, Time start, Time t, Sensor sensor) {
    for (; next && next->time <= t; next = reader->next())
      if (next->time > start) feed(methods, *next, sensor);
  }
};

// The measurements outside DatasetStream (wheel odometry, GNSS, the IMU's orientation), merged
// into it by time: everything up to `t` is fed before the stream's item at t.
struct SideStreams {
  Time start;
  SideSeries<io::OdometrySample> odometry;
  SideSeries<io::GnssFix> gnss;
  SideSeries<io::ImuOrientation> orientation;

  SideStreams(const io::Dataset& dataset, Time start_time)
      : start(start_time),
        odometry(dataset.odometry_series()),
        gnss(dataset.gnss_series()),
        orientation(dataset.imu_orientation_series()) {}

  void feed_until(std::vector<MethodState>& methods, Time t) {
    odometry.feed_until(methods, start, t, Sensor::kOdometry);
    gnss.feed_until(methods, start, t, Sensor::kGnss);
    orientation.feed_until(methods, start, t, Sensor::kImu);
  }
};

void stream_dataset(const io::Dataset& dataset, Time start, double duration, std::vector<MethodState>& methods,
                    const StageProgress& progress) {
  io::DatasetStream stream = dataset.stream();
  SideStreams side{dataset, start};
  double last_report = -1.0;
  while (auto m = stream.next()) {
    side.feed_until(methods, std::visit([](const auto& x) { return x.time; }, *m));
    if (const auto* imu = std::get_if<ImuSample>(&*m)) {
      if (imu->time > start) feed(methods, *imu, Sensor::kImu);
    } else if (const auto* scan = std::get_if<LidarScan>(&*m)) {
      feed(methods, *scan, Sensor::kLidar);
    } else if (const auto* frame = std::get_if<CameraFrame>(&*m)) {
      feed(methods, *frame, Sensor::kCamera);
    }
    const Time t = std::visit([](const auto& x) { return x.time; }, *m);
    if (progress && duration > 0.0 && t - last_report > 1.0) {
      progress("navigating", std::clamp((t - start) / duration, 0.0, 1.0));
      last_report = t;
    }
  }
  side.feed_until(methods, std::numeric_limits<double>::infinity());
  for (MethodState& m : methods) m.navigator->flush();
  if (progress) progress("navigating", 1.0);
}

void evaluate(const io::Dataset& dataset, const RunConfig& config, MethodRun& r) {
  if (dataset.groundtruth_series().empty() || r.trajectory.size() < 3) return;
  const bool sim3 = r.method == Method::kVisual || r.method == Method::kVisualOrb;
  try {
    r.metrics = compute_metrics(dataset.groundtruth_series(), r.trajectory, sim3, config.metrics_rate);
  } catch (const Error& e) {
    r.note += std::string("; no error figures: ") + e.what();
  }
}

}  // namespace

SensorRig sensor_rig(const io::Dataset& dataset) {
  SensorRig rig;
  const io::SensorsInfo& s = dataset.sensors();
  if (s.lidar) rig.T_body_lidar = s.lidar->T_body_sensor;
  if (s.odometry) rig.T_body_odometry = s.odometry->T_body_sensor;
  if (s.gnss) rig.T_body_gnss = s.gnss->T_body_sensor;
  if (s.camera) {
    rig.T_body_camera = s.camera->T_body_sensor;
    vision::PinholeCamera camera;
    camera.width = s.camera->width;
    camera.height = s.camera->height;
    camera.fx = s.camera->fx;
    camera.fy = s.camera->fy;
    camera.cx = s.camera->cx;
    camera.cy = s.camera->cy;
    camera.distortion = s.camera->distortion;
    rig.camera = camera;
    if (!s.camera->inverse_response.empty() || !s.camera->vignette.empty())
      rig.photometric.emplace(s.camera->inverse_response, s.camera->vignette, camera.width, camera.height);
  }
  return rig;
}

AvailableSensors available_sensors(const io::Dataset& dataset) {
  AvailableSensors have;
  have.imu = !dataset.imu_series().empty();
  have.lidar = dataset.sensors().lidar && !dataset.lidar_index().empty();
  have.camera = dataset.sensors().camera && !dataset.camera_index().empty();
  have.odometry = !dataset.odometry_series().empty();
  have.gnss = !dataset.gnss_series().empty();
  return have;
}

std::optional<NavigatorConfig> method_config(Method method, const RunConfig& config, bool have_imu, bool have_lidar,
                                             bool have_camera, std::string& why) {
  return method_config(method, config, AvailableSensors{have_imu, have_lidar, have_camera, false, false}, why);
}

std::optional<NavigatorConfig> method_config(Method method, const RunConfig& config, const AvailableSensors& have,
                                             std::string& why) {
  const bool have_imu = have.imu, have_lidar = have.lidar, have_camera = have.camera;
  NavigatorConfig c = config.navigator;
  c.use_imu = have_imu;
  c.use_lidar = have_lidar;
  c.use_camera = have_camera;
  c.use_odometry = have.odometry && have_imu;
  c.use_gnss = have.gnss && have_imu;
  auto need = [&why](bool have, const char* what) {
    if (!have) why = std::string("no ") + what;
    return have;
  };
  switch (method) {
    case Method::kIns:
      if (!need(have_imu, "IMU")) return std::nullopt;
      c.use_lidar = c.use_camera = c.use_odometry = c.use_gnss = false;
      c.imu_orientation = ImuOrientationUse::kUnused;  // free inertial
      c.output = PoseSource::kFused;
      break;
    case Method::kLidar:
    case Method::kLidarPaper:
      if (!need(have_lidar, "LiDAR scans")) return std::nullopt;
      c.use_imu = c.use_camera = c.use_odometry = c.use_gnss = false;
      c.output = PoseSource::kLidarOdometry;
      break;
    case Method::kVisual:
    case Method::kVisualOrb:
      if (!need(have_camera, "camera images")) return std::nullopt;
      c.use_odometry = c.use_gnss = false;
      c.output = PoseSource::kVisualOdometry;  // the IMU's rotation and the LiDAR's scale, no fusion
      c.visual_odometry = method == Method::kVisualOrb ? VisualOdometryKind::kOrb : VisualOdometryKind::kDirect;
      break;
    case Method::kLidarIns:
      if (!need(have_imu, "IMU") || !need(have_lidar, "LiDAR scans")) return std::nullopt;
      c.use_camera = c.use_odometry = c.use_gnss = false;
      c.output = PoseSource::kFused;
      break;
    case Method::kOdometryIns:
    case Method::kOdometryGnssIns:
      if (!need(have_imu, "IMU") || !need(have.odometry, "wheel odometry")) return std::nullopt;
      if (method == Method::kOdometryGnssIns && !need(have.gnss, "GNSS fixes")) return std::nullopt;
      c.use_lidar = c.use_camera = false;
      c.use_gnss = method == Method::kOdometryGnssIns;
      c.output = PoseSource::kFused;
      break;
    default:
      if (!need(have_imu, "IMU") || !need(have_lidar || have_camera || have.odometry || have.gnss,
                                          "aiding sensor (LiDAR, camera, wheel odometry or GNSS)"))
        return std::nullopt;
      c.output = PoseSource::kFused;
      break;
  }
  c.filter.mode = filter_mode(method, config);
  if (uses_paper_lidar(method)) c.lidar.mode = lidar::OdometryMode::kPaper;
  return c;
}

namespace {

// Seconds for a note, to the millisecond, without the sign of a time that rounds to zero (a start
// just before a first scan at t = 0).
std::string note_seconds(Time t) {
  const std::string text = fmt::format("{:.3f}", t);
  return text == "-0.000" ? "0.000" : text;
}

// Where the run starts and which sensors (and ground truth) the dataset lacks, for the report.
void add_start_notes(const io::Dataset& dataset, const InitialState& init, const AvailableSensors& have,
                     std::vector<std::string>& notes) {
  const std::string where = fmt::format("heading from {}, position from {}", init.heading_source, init.position_source);
  if (init.kind == StartKind::kStaticAlignment) {
    notes.push_back(fmt::format("start at t = {} s after a still window of {:.1f} s; {}", note_seconds(init.state.time),
                                init.still_window.duration(), where));
  } else if (init.kind == StartKind::kNoImu) {
    notes.push_back(
        fmt::format("start at t = {} s, at the first scan or image; {}", note_seconds(init.state.time), where));
  } else {
    notes.push_back(fmt::format("start at t = {} s without a still window ({}); {}", note_seconds(init.state.time),
                                init.note, where));
  }
  if (!have.imu) notes.push_back("no IMU samples: inertial methods skipped, the odometries run alone");
  if (!have.lidar) notes.push_back("no LiDAR scans: LiDAR methods skipped, filters run without sub-filter 1");
  if (!have.camera) notes.push_back("no camera frames: visual methods skipped, filters run without sub-filter 2");
  if (dataset.groundtruth_series().empty()) notes.push_back("no ground truth: trajectories only, no error figures");
}

// The navigators of the requested methods that the dataset's sensors allow, each recording its
// trajectory at the output rate.
struct StartedMethods {
  std::vector<MethodState> running;
  std::vector<std::size_t> slot;         // per requested method: its index into running, npos when skipped
  std::vector<std::string> skip_reason;  // per requested method: why it was skipped
};

StartedMethods start_methods(const io::Dataset& dataset, const RunConfig& config, const InitialState& init,
                             const AvailableSensors& have) {
  // every method's filter takes the dataset's IMU figures and a prior widened for a moving start
  RunConfig with_imu_info = config;
  if (dataset.sensors().imu) apply_imu_info(*dataset.sensors().imu, with_imu_info.navigator.filter);
  fusion::InitialUncertainty& prior = with_imu_info.navigator.filter.initial;
  prior = moving_start_uncertainty(init, init.state.v_nav.norm() > 0.0, prior);
  StartedMethods started;
  started.slot.assign(config.methods.size(), std::string::npos);
  started.skip_reason.resize(config.methods.size());
  for (std::size_t i = 0; i < config.methods.size(); ++i) {
    const std::optional<NavigatorConfig> nc =
        method_config(config.methods[i], with_imu_info, have, started.skip_reason[i]);
    if (!nc) continue;
    MethodState m;
    m.run.method = config.methods[i];
    m.output_rate = config.output_rate;
    m.navigator = std::make_unique<Navigator>(*nc, sensor_rig(dataset), NavigatorStart{init.state});
    started.slot[i] = started.running.size();
    started.running.push_back(std::move(m));
  }
  // after the last push_back: the outputs hold pointers into `running`
  for (MethodState& m : started.running) {
    Trajectory* trajectory = &m.run.trajectory;
    const double rate = m.output_rate;
    m.navigator->set_output([trajectory, rate](const NavigatorOutput& out) { record(*trajectory, out, rate); });
  }
  return started;
}

}  // namespace

RunResult run(const io::Dataset& dataset, const RunConfig& config, const StageProgress& progress) {
  if (config.methods.empty()) throw Error("run: no method requested");
  RunResult result;
  result.dataset = dataset.root();
  result.config = config;
  result.notes = dataset.notes();
  const InitialState init = initial_state(dataset);
  const AvailableSensors have = available_sensors(dataset);
  result.duration = dataset_duration(dataset);
  add_start_notes(dataset, init, have, result.notes);

  StartedMethods started = start_methods(dataset, config, init, have);
  stream_dataset(dataset, init.state.time, result.duration, started.running, progress);

  for (std::size_t i = 0; i < config.methods.size(); ++i) {
    if (started.slot[i] == std::string::npos) {
      result.methods.push_back(skipped(config.methods[i], started.skip_reason[i]));
      continue;
    }
    MethodState& m = started.running[started.slot[i]];
    m.run.ran = true;
    m.run.note = method_note(m);
    m.run.stats = m.navigator->stats();
    m.run.seconds = m.run.stats.seconds;
    m.run.realtime_factor = m.run.seconds > 0.0 ? result.duration / m.run.seconds : 0.0;
    evaluate(dataset, config, m.run);
    result.methods.push_back(std::move(m.run));
  }
  return result;
}

namespace {

void write_config(const RunConfig& config, const std::string& path) {
  std::ofstream file(path);
  file << to_yaml(config);
  if (!file) throw FileError(path, "cannot write");
}

nlohmann::json statistics_json(const eval::ErrorStatistics& s) {
  return {{"mean", s.mean}, {"p95", s.p95}, {"rmse", s.rmse}, {"median", s.median},
          {"std", s.std},   {"min", s.min}, {"max", s.max},   {"count", s.count}};
}

}  // namespace

std::string metrics_json(const RunResult& result) {
  nlohmann::json methods = nlohmann::json::object();
  for (const MethodRun& m : result.methods) {
    nlohmann::json j;
    j["ran"] = m.ran;
    j["note"] = m.note;
    j["seconds"] = m.seconds;
    j["realtime_factor"] = m.realtime_factor;
    // The slowest steps, against the sensors' periods (0.1 s LiDAR, 33 ms camera)
    for (const auto& [name, steps] : {std::pair{"scan_seconds_p99", &m.stats.scan_seconds},
                                      std::pair{"frame_seconds_p99", &m.stats.frame_seconds}}) {
      if (!steps->empty()) j[name] = eval::percentile(*steps, 0.99);
    }
    j["poses"] = m.trajectory.size();
    if (!m.trajectory.empty()) {
      const Eigen::Vector3d p = m.trajectory.poses().back().translation();
      j["final_position"] = {p.x(), p.y(), p.z()};
    }
    if (m.metrics) {
      const MethodMetrics& x = *m.metrics;
      j["mean"] = x.horizontal.mean;
      j["p95"] = x.horizontal.p95;
      j["rmse"] = x.horizontal.rmse;
      j["max"] = x.horizontal.max;
      j["final"] = x.final_horizontal;
      j["coverage"] = x.coverage;
      j["horizontal"] = statistics_json(x.horizontal);
      j["ate_alignment"] = x.ate_alignment;
      j["ate"] = x.ate ? statistics_json(*x.ate) : nlohmann::json(nullptr);
      if (!x.ate_note.empty()) j["ate_note"] = x.ate_note;
    }
    methods[to_string(m.method)] = j;
  }
  const nlohmann::json out = {{"dataset", result.dataset},
                              {"duration", result.duration},
                              {"methods", methods},
                              {"notes", result.notes},
                              {"unit", "m, horizontal position error, no alignment"},
                              {"config", config_json(result.config)}};
  return out.dump(2);
}

void write_run(const RunResult& result, const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw FileError(out_dir, "cannot create the output folder: " + ec.message());
  for (const MethodRun& m : result.methods)
    if (m.ran && !m.trajectory.empty()) io::write_tum(out_dir + "/" + to_string(m.method) + ".tum", m.trajectory);
  const std::string path = out_dir + "/metrics.json";
  std::ofstream file(path);
  file << metrics_json(result) << "\n";
  if (!file) throw FileError(path, "cannot write");
  write_config(result.config, out_dir + "/config.yaml");
}

}  // namespace fednav::pipeline
