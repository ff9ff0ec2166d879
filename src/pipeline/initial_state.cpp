#include <fednav/core/error.hpp>
#include <fednav/core/euler.hpp>
#include <fednav/pipeline/initial_state.hpp>

#include <algorithm>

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
  if (!dataset.groundtruth().empty()) {
    const auto gt = groundtruth_at(dataset, *first);
    const NavState start = gt ? *gt : dataset.groundtruth().front();
    out.state.R_nav_body = start.T_world_body.rotation();
    out.state.p_nav = start.T_world_body.translation();
    out.heading_source = out.position_source = "groundtruth";
  }
  return out;
}

}  // namespace

InitialState initial_state(const io::Dataset& dataset, const ins::StillDetectorConfig& still) {
  if (dataset.imu().empty()) return start_without_imu(dataset);
  ins::AlignmentConfig config;
  config.still = still;
  if (dataset.sensors().imu) config.still.gravity = dataset.sensors().imu->gravity;
  const bool have_gt = !dataset.groundtruth().empty();
  // The heading is known at the start when there is ground truth; without it the magnetometer
  // gives it (and with neither, yaw 0 defines the navigation frame).
  config.initial_yaw = std::nullopt;
  if (have_gt || dataset.magnetometer().empty()) config.initial_yaw = 0.0;

  ins::AlignmentResult aligned;
  try {
    aligned = ins::align_static(dataset.imu(), dataset.magnetometer(), config);
  } catch (const Error& e) {
    throw Error(dataset.root() + ": static alignment failed: " + e.what());
  }
  InitialState out;
  out.state = aligned.state;
  out.still_window = aligned.window;
  out.heading_source = have_gt ? "groundtruth" : (aligned.heading_from_magnetometer ? "magnetometer" : "none (yaw 0)");
  out.position_source = "origin";
  if (have_gt) {
    const auto gt = groundtruth_at(dataset, aligned.state.time);
    const NavState start = gt ? *gt : dataset.groundtruth().front();
    EulerZYX angles = to_euler_zyx(aligned.state.R_nav_body);  // roll and pitch from levelling
    angles.yaw = to_euler_zyx(start.T_world_body.rotation()).yaw;
    out.state.R_nav_body = from_euler_zyx(angles);
    out.state.p_nav = start.T_world_body.translation();
    out.position_source = "groundtruth";
  }
  return out;
}

}  // namespace fednav::pipeline
