#include <fednav/core/error.hpp>
#include <fednav/core/euler.hpp>
#include <fednav/pipeline/initial_state.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace fednav::pipeline {

std::optional<NavState> state_at(const std::vector<NavState>& states, Time t) {
  if (states.empty() || t < states.front().time || t > states.back().time) return std::nullopt;
  const auto after =
      std::lower_bound(states.begin(), states.end(), t, [](const NavState& s, Time x) { return s.time < x; });
  if (after == states.begin()) return *after;
  const auto before = after - 1;
  const double span = after->time - before->time;
  const double u = span > 0.0 ? (t - before->time) / span : 0.0;
  NavState s = *before;
  s.time = t;
  s.T_world_body = SE3::interpolate(before->T_world_body, after->T_world_body, u);
  s.v_world = (1.0 - u) * before->v_world + u * after->v_world;
  return s;
}

std::optional<NavState> groundtruth_at(const io::Dataset& dataset, Time t) {
  return state_at(dataset.groundtruth(), t);
}

namespace {

// groundtruth_at without holding the ground truth: the two states around t, read from the front
// (the start of a run is near the front).
std::optional<NavState> start_groundtruth_at(const io::Dataset& dataset, Time t) {
  const io::SampleSeries<NavState>& series = dataset.groundtruth_series();
  if (series.empty() || t < series.first_time() || t > series.last_time()) return std::nullopt;
  const auto reader = series.reader();
  std::optional<NavState> before;
  while (std::optional<NavState> after = reader->next()) {
    if (after->time >= t) return before ? state_at({*before, *after}, t) : after;
    before = after;
  }
  return std::nullopt;
}

// Without an IMU: the pose of the ground truth (else the origin) just before the first scan or
// image, which the odometries then start from.
InitialState start_without_imu(const io::Dataset& dataset) {
  std::optional<Time> first;
  for (const auto* index : {&dataset.lidar_index(), &dataset.camera_index()})
    if (!index->empty()) first = std::min(first.value_or(index->front().time), index->front().time);
  if (!first) throw Error(dataset.root() + ": the dataset has no IMU samples, LiDAR scans or camera images");
  InitialState out;
  out.state.time = *first - 1e-6;
  out.heading_source = "none (yaw 0)";
  out.position_source = "origin";
  out.kind = StartKind::kNoImu;
  if (!dataset.groundtruth_series().empty()) {
    const auto gt = start_groundtruth_at(dataset, *first);
    const NavState start = gt ? *gt : *dataset.groundtruth_series().first();
    out.state.R_nav_body = start.T_world_body.rotation();
    out.state.p_nav = start.T_world_body.translation();
    out.heading_source = out.position_source = "groundtruth";
  }
  return out;
}

// The wheel odometry's velocity at t in body axes (its mounting from the dataset, identity when
// unknown), from the message nearest t within 0.2 s; nothing without one.
std::optional<Eigen::Vector3d> odometry_velocity_at(const io::Dataset& dataset, Time t) {
  const std::vector<io::OdometrySample> odo = io::samples_between(dataset.odometry_series(), t - 0.2, t + 0.2);
  const io::OdometrySample* best = nullptr;
  for (const io::OdometrySample& s : odo)  // the later of two equally near
    if (!best || std::abs(s.time - t) <= std::abs(best->time - t)) best = &s;
  if (!best || !best->linear_velocity.allFinite()) return std::nullopt;
  const SO3 R_body_odo = dataset.sensors().odometry ? dataset.sensors().odometry->T_body_sensor.rotation() : SO3();
  return R_body_odo * best->linear_velocity;
}

// With ground truth the start is known: its yaw (roll and pitch stay the levelling's or the
// AHRS's) and its position at the start time.
void start_at_groundtruth(const io::Dataset& dataset, InitialState& out) {
  if (dataset.groundtruth_series().empty()) return;
  const auto gt = start_groundtruth_at(dataset, out.state.time);
  const NavState start = gt ? *gt : *dataset.groundtruth_series().first();
  EulerZYX angles = to_euler_zyx(out.state.R_nav_body);
  angles.yaw = to_euler_zyx(start.T_world_body.rotation()).yaw;
  const SO3 R = from_euler_zyx(angles);
  out.state.v_nav = R * (out.state.R_nav_body.inverse() * out.state.v_nav);  // body velocity kept
  out.state.R_nav_body = R;
  out.state.p_nav = start.T_world_body.translation();
  out.heading_source = "groundtruth";
  out.position_source = "groundtruth";
}

// Without ground truth the origin is the wheel base's start when the odometry's mounting is known
// (the pose a ROS robot reports starts there), else the body's.
void place_origin(const io::Dataset& dataset, InitialState& out) {
  if (out.position_source != "origin" || !dataset.sensors().odometry) return;
  out.state.p_nav = -(out.state.R_nav_body * dataset.sensors().odometry->T_body_sensor.translation());
  out.position_source = "origin (the wheel base's start)";
}

// Rules 1 and 2 of initial_state.hpp, at the first IMU sample.
InitialState moving_start(const io::Dataset& dataset, const std::vector<ImuSample>& imu, const StartOptions& options,
                          const std::string& why) {
  InitialState out;
  out.state.time = imu.front().time;
  out.position_source = "origin";
  const std::optional<io::ImuOrientation> orientation = dataset.imu_orientation_series().first();
  if (orientation && orientation->time - imu.front().time < 1.0) {
    out.kind = StartKind::kImuOrientation;
    out.state.R_nav_body = orientation->R_ref_imu;
    out.heading_source = "imu orientation";
    out.note = why + ": moving start, attitude from the IMU's own orientation (navigation frame = its reference)";
  } else {
    if (!(options.levelling_window > 0.0)) throw Error("initial state: levelling_window must be > 0");
    // the mean rate is not the gyro bias here: the robot turns
    const ins::LevellingResult level =
        ins::level(imu, ins::TimeInterval{imu.front().time, imu.front().time + options.levelling_window});
    out.kind = StartKind::kMovingLevelling;
    out.state.R_nav_body = from_euler_zyx(EulerZYX{0.0, level.pitch, level.roll});
    out.heading_source = "none (yaw 0)";
    out.note = fmt::format("{}: moving start, roll and pitch from the mean specific force of the first {} s, yaw 0",
                           why, options.levelling_window);
  }
  if (const auto v = odometry_velocity_at(dataset, out.state.time)) {
    out.state.v_nav = out.state.R_nav_body * *v;
    out.note += fmt::format("; velocity {:.2f} m/s from the wheel odometry", v->norm());
  }
  start_at_groundtruth(dataset, out);
  place_origin(dataset, out);
  return out;
}

}  // namespace

fusion::InitialUncertainty moving_start_uncertainty(const InitialState& start, bool velocity_known,
                                                    const fusion::InitialUncertainty& base) {
  fusion::InitialUncertainty u = base;
  if (start.kind != StartKind::kImuOrientation && start.kind != StartKind::kMovingLevelling) return u;
  const bool ahrs = start.kind == StartKind::kImuOrientation;
  u.gyro_bias = 0.01;
  u.tilt = ahrs ? 0.035 : 0.05;
  u.heading = ahrs ? 0.035 : 0.02;
  u.velocity = velocity_known ? 0.1 : 0.5;
  return u;
}

InitialState initial_state(const io::Dataset& dataset, const StartOptions& options) {
  if (dataset.imu_series().empty()) return start_without_imu(dataset);
  if (!(options.still_search > 0.0)) throw Error("initial state: still_search must be > 0");
  ins::AlignmentConfig config;
  config.still = options.still;
  if (dataset.sensors().imu) config.still.gravity = dataset.sensors().imu->gravity;
  const bool have_gt = !dataset.groundtruth_series().empty();
  // The heading is known at the start when there is ground truth; without it the magnetometer
  // gives it (and with neither, yaw 0 defines the navigation frame).
  config.initial_yaw = std::nullopt;
  if (have_gt || dataset.magnetometer_series().empty()) config.initial_yaw = 0.0;

  const Time t0 = dataset.imu_series().first_time();
  const Time search_end = t0 + options.still_search;
  const std::vector<ImuSample> imu = io::samples_between(dataset.imu_series(), t0, search_end);
  ins::AlignmentResult aligned;
  try {
    aligned = ins::align_static(imu, io::samples_between(dataset.magnetometer_series(), t0, search_end), config);
  } catch (const Error& e) {
    if (options.moving_start == MovingStart::kRefuse)
      throw Error(dataset.root() + ": static alignment failed: " + e.what());
    return moving_start(dataset, imu, options, e.what());
  }
  InitialState out;
  out.state = aligned.state;
  out.still_window = aligned.window;
  out.heading_source = have_gt ? "groundtruth" : (aligned.heading_from_magnetometer ? "magnetometer" : "none (yaw 0)");
  out.position_source = "origin";
  start_at_groundtruth(dataset, out);
  place_origin(dataset, out);
  return out;
}

}  // namespace fednav::pipeline
