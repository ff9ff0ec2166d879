#include <fednav/pipeline/navigator.hpp>

#include "pipeline/gnss_frame.hpp"
#include "pipeline/lidar_front_end.hpp"
#include "pipeline/measurement_buffer.hpp"
#include "pipeline/visual_front_end.hpp"

#include <fednav/core/cpu_time.hpp>
#include <fednav/core/error.hpp>
#include <fednav/core/euler.hpp>
#include <fednav/vision/orb_odometry.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

namespace fednav::pipeline {

const char* to_string(Sensor sensor) {
  switch (sensor) {
    case Sensor::kImu:
      return "imu";
    case Sensor::kLidar:
      return "lidar";
    case Sensor::kCamera:
      return "camera";
    case Sensor::kOdometry:
      return "odometry";
    case Sensor::kGnss:
      return "gnss";
  }
  return "?";
}

const char* to_string(SensorState state) {
  switch (state) {
    case SensorState::kUnused:
      return "unused";
    case SensorState::kWaiting:
      return "waiting";
    case SensorState::kHealthy:
      return "healthy";
    case SensorState::kSilent:
      return "silent";
    case SensorState::kLost:
      return "lost";
    case SensorState::kExcluded:
      return "excluded";
  }
  return "?";
}

fusion::NavigatorConfig NavigatorConfig::default_filter_config() {
  fusion::NavigatorConfig c;
  c.error_model = ins::ErrorModelKind::k15;
  c.strapdown.hold_vertical = false;
  c.record_history = false;
  c.visual.velocity_noise = 0.15;
  c.visual.scale_markov_sigma = 0.3;
  c.visual.scale_tau = 30.0;
  c.max_fix_latency = 0.06;
  return c;
}

NavigatorConfig federation_member(const NavigatorConfig& whole, fusion::FederationRole role, Sensor sensor) {
  NavigatorConfig c = whole;
  c.filter.role = role;
  c.output = PoseSource::kFused;
  if (role == fusion::FederationRole::kMainFilter) {
    c.filter.use_lidar = whole.use_lidar;
    c.filter.use_visual = whole.use_camera;
    c.filter.use_odometry = c.filter.use_gnss = false;
    c.use_lidar = c.use_camera = c.use_odometry = c.use_gnss = false;
    return c;
  }
  if (role != fusion::FederationRole::kSubFilter || (sensor != Sensor::kLidar && sensor != Sensor::kCamera))
    throw Error("navigator: a federation member is the main filter or the LiDAR's or camera's sub-filter");
  c.use_lidar = sensor == Sensor::kLidar;
  c.use_camera = sensor == Sensor::kCamera;
  c.use_odometry = c.use_gnss = false;
  c.nonholonomic_rate = 0.0;  // the main filter's
  c.imu_orientation = ImuOrientationUse::kUnused;
  return c;
}

namespace {

void check(const NavigatorConfig& c, const SensorRig& rig) {
  auto fail = [](const std::string& what) { throw Error("navigator: " + what); };
  if (c.output == PoseSource::kFused && !c.use_imu) fail("a fused pose needs the IMU (use_imu)");
  if (c.output == PoseSource::kLidarOdometry && !c.use_lidar) fail("a LiDAR-odometry pose needs use_lidar");
  if (c.output == PoseSource::kVisualOdometry && !c.use_camera) fail("a VO pose needs use_camera");
  if (c.use_lidar && !rig.T_body_lidar) fail("use_lidar without the LiDAR's mounting (SensorRig::T_body_lidar)");
  if (c.use_camera && (!rig.T_body_camera || !rig.camera))
    fail("use_camera without the camera's mounting and intrinsics (SensorRig)");
  if (!(c.max_latency >= 0.0) || !std::isfinite(c.max_latency)) fail("max_latency must be >= 0");
  if (!(c.silence_timeout > 0.0)) fail("silence_timeout must be positive");
  if (!(c.nonholonomic_rate >= 0.0)) fail("nonholonomic_rate must be >= 0");
  if (!(c.imu_orientation_rate > 0.0)) fail("imu_orientation_rate must be positive");
  if (!(c.gnss_alignment_distance > 0.0)) fail("gnss_alignment_distance must be positive");
  if (!(c.gnss_silence_timeout > 0.0)) fail("gnss_silence_timeout must be positive");
  const bool any_sensor = c.use_lidar || c.use_camera || c.use_odometry || c.use_gnss;
  if (c.filter.role != fusion::FederationRole::kWhole && c.output != PoseSource::kFused)
    fail("a member of a federation gives the fused pose (output fused)");
  if (c.filter.role == fusion::FederationRole::kMainFilter && any_sensor)
    fail("the main filter of a federation takes the IMU only: its sensors are the sub-filters'");
  // the common-state measurements are the main filter's: a sub-filter's would be counted twice
  if (c.filter.role == fusion::FederationRole::kSubFilter &&
      (c.nonholonomic_rate > 0.0 || c.imu_orientation != ImuOrientationUse::kUnused))
    fail("a sub-filter of a federation applies no non-holonomic constraint or IMU orientation (the main filter does)");
}

// The sub-filter of a sensor; none for the IMU (the common reference, not a sub-filter).
std::optional<fusion::SubFilterKind> sub_filter(Sensor sensor) {
  switch (sensor) {
    case Sensor::kLidar:
      return fusion::SubFilterKind::kLidar;
    case Sensor::kCamera:
      return fusion::SubFilterKind::kVisual;
    case Sensor::kOdometry:
      return fusion::SubFilterKind::kOdometry;
    case Sensor::kGnss:
      return fusion::SubFilterKind::kGnss;
    case Sensor::kImu:
      break;
  }
  return std::nullopt;
}

const char* outcome_text(fusion::FixOutcome outcome) {
  switch (outcome) {
    case fusion::FixOutcome::kUpdated:
      return "fused";
    case fusion::FixOutcome::kGated:
      return "refused by the chi-square gate";
    case fusion::FixOutcome::kMonitored:
      return "excluded by fault detection (monitored)";
    case fusion::FixOutcome::kFlagged:
      return "flagged bad by the sensor";
    case fusion::FixOutcome::kIgnored:
      return "sensor switched off";
    case fusion::FixOutcome::kRefusedNoImu:
      return "refused: no IMU sample yet";
    case fusion::FixOutcome::kRefusedTime:
      return "refused: out of order or too far from the INS time";
    case fusion::FixOutcome::kRefusedNonFinite:
      return "refused: not finite";
    case fusion::FixOutcome::kRefusedNumerics:
      return "refused: numerics";
    case fusion::FixOutcome::kQueued:
      return "held until the INS reaches its time";
  }
  return "?";
}

std::unique_ptr<vision::VisualOdometry> make_vo(const NavigatorConfig& c, const vision::PinholeCamera& camera) {
  if (c.visual_odometry == VisualOdometryKind::kOrb) return vision::make_orb_odometry(camera);
  return vision::make_direct_odometry(camera, c.direct);
}

// 1σ of a covariance block: the square root of its largest eigenvalue.
double largest_sigma(const Eigen::MatrixXd& block) {
  if (block.size() == 0) return 0.0;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(block);
  return std::sqrt(std::max(eig.eigenvalues().maxCoeff(), 0.0));
}

}  // namespace

struct Navigator::Impl {
  NavigatorConfig config;
  SensorRig rig;
  MeasurementBuffer buffer;
  std::unique_ptr<fusion::FederatedNavigator> filter;
  std::optional<LidarFrontEnd> lidar;
  std::optional<VisualFrontEnd> visual;
  std::function<void(const NavigatorOutput&)> on_output;
  NavigatorOutput latest;
  NavigatorStats stats;
  std::array<bool, kAllSensors.size()> lost{};          // per Sensor: the front end could not use its latest data
  Time now = 0.0;                                       // latest processed time
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();  // of the alignment, for the open-loop prior
  std::optional<ImuSample> last_imu;
  std::optional<Time> last_nonholonomic;  // INS time of the last non-holonomic update
  std::optional<Time> last_attitude;      // time of the last attitude fix
  std::optional<SO3> R_nav_ref;           // AHRS reference frame → nav, tied at its first message
  GnssFrame gnss_frame{1.0};
  SO3 R_gyro;                                                       // body rotation integrated since the previous image
  std::optional<SO3> R_nav_cam_previous;                            // fused camera attitude at the previous image
  std::optional<lidar::OdometryResult> last_lidar, previous_lidar;  // metric reference without fusion
  struct ScanAnchor {
    SE3 T_odometry;            // the odometry's pose at the last scan
    SE3 T_ins;                 // the fused INS there, after the scan's update
    double position_variance;  // m², of the fused state then
    double rotation_variance;  // rad²
  };
  std::optional<ScanAnchor> scan_anchor;

  Impl(const NavigatorConfig& c, const SensorRig& r, const NavigatorStart& start);

  // `passed`: the sensor sends nothing older after this (≥ key; key when not given).
  AddResult offer(Sensor sensor, Time key, BufferedMeasurement m, std::optional<Time> passed = std::nullopt);
  void drain(bool flush);
  void process(const Buffered& b);
  void process_imu(const ImuSample& sample);
  void process_scan(const LidarScan& scan);
  void process_frame(const CameraFrame& frame);
  void process_odometry(const io::OdometrySample& odometry);
  void process_gnss(const io::GnssFix& fix);
  void process_orientation(const io::ImuOrientation& orientation);
  [[nodiscard]] std::optional<lidar::MotionPrediction> predict_scan(Time t) const;
  [[nodiscard]] std::pair<double, double> fused_sigmas() const;
  void anchor_scan(const lidar::OdometryResult& r);
  [[nodiscard]] std::optional<SO3> camera_rotation(Time t);
  [[nodiscard]] std::optional<SE3> metric_reference(Time t) const;
  [[nodiscard]] Eigen::Vector3d body_rate() const;
  void note_fix(Sensor sensor, const fusion::FixReport& report);
  void update_health();
  void emit(Time t, const NavState& state);
};

Navigator::Impl::Impl(const NavigatorConfig& c, const SensorRig& r, const NavigatorStart& start)
    : config(c),
      rig(r),
      buffer(c.max_latency),
      now(start.state.time),
      gyro_bias(start.state.gyro_bias),
      gnss_frame(c.gnss_alignment_distance) {
  check(c, r);
  const SE3 T_nav_body0(start.state.R_nav_body, start.state.p_nav);
  if (c.output == PoseSource::kFused) {
    fusion::NavigatorConfig fc = c.filter;
    if (fc.role != fusion::FederationRole::kMainFilter) {  // the main filter's sub-filters are remote
      fc.use_lidar = c.use_lidar;
      fc.use_visual = c.use_camera;
      fc.use_odometry = c.use_odometry;
      fc.use_gnss = c.use_gnss;
    }
    filter = std::make_unique<fusion::FederatedNavigator>(fc, start.state);
  }
  if (c.use_lidar) lidar.emplace(c.lidar, *r.T_body_lidar, T_nav_body0);
  if (c.use_camera) visual.emplace(make_vo(c, *r.camera), *r.T_body_camera, c.visual, T_nav_body0, r.photometric);
  latest.time = start.state.time;
  latest.state = ins::to_nav_state(start.state);
  for (Sensor s : kAllSensors) latest.health[index(s)].state = SensorState::kUnused;
  if (c.use_imu) latest.health[index(Sensor::kImu)].state = SensorState::kWaiting;
  if (c.use_lidar) latest.health[index(Sensor::kLidar)].state = SensorState::kWaiting;
  if (c.use_camera) latest.health[index(Sensor::kCamera)].state = SensorState::kWaiting;
  // the wheel odometry and the GNSS aid only the fused pose (sub-filters 3 and 4)
  if (c.use_odometry && filter) latest.health[index(Sensor::kOdometry)].state = SensorState::kWaiting;
  if (c.use_gnss && filter) latest.health[index(Sensor::kGnss)].state = SensorState::kWaiting;
  if (c.sensors_in_order) {
    std::vector<bool> expected(kAllSensors.size());
    for (Sensor s : kAllSensors) expected[index(s)] = latest.health[index(s)].state != SensorState::kUnused;
    buffer = MeasurementBuffer(c.max_latency, std::move(expected));
  }
}

AddResult Navigator::Impl::offer(Sensor sensor, Time key, BufferedMeasurement m, std::optional<Time> passed) {
  SensorHealth& h = latest.health[index(sensor)];
  ++h.received;
  auto refuse = [&](AddOutcome outcome, std::string why) {
    ++h.refused;
    return AddResult{outcome, std::string(to_string(sensor)) + ": " + why};
  };
  if (h.state == SensorState::kUnused) return refuse(AddOutcome::kUnusedSensor, "not used by this configuration");
  if (!std::isfinite(key)) return refuse(AddOutcome::kBadData, "time is not finite");
  if (!buffer.accepts(key))
    return refuse(AddOutcome::kTooLate, "time " + std::to_string(key) + " s is older than the data already used (" +
                                            std::to_string(*buffer.released()) + " s, max_latency " +
                                            std::to_string(config.max_latency) + " s)");
  buffer.push(key, std::move(m), index(sensor), passed.value_or(key));
  drain(false);
  return {};
}

void Navigator::Impl::drain(bool flush) {
  while (auto next = buffer.pop(flush)) process(*next);
}

void Navigator::Impl::process(const Buffered& b) {
  now = std::max(now, b.key);
  if (const auto* imu = std::get_if<ImuSample>(&b.measurement)) {
    process_imu(*imu);
  } else if (const auto* scan = std::get_if<LidarScan>(&b.measurement)) {
    process_scan(*scan);
  } else if (const auto* frame = std::get_if<CameraFrame>(&b.measurement)) {
    process_frame(*frame);
  } else if (const auto* odometry = std::get_if<io::OdometrySample>(&b.measurement)) {
    process_odometry(*odometry);
  } else if (const auto* fix = std::get_if<io::GnssFix>(&b.measurement)) {
    process_gnss(*fix);
  } else {
    process_orientation(std::get<io::ImuOrientation>(b.measurement));
  }
}

Eigen::Vector3d Navigator::Impl::body_rate() const {
  if (!last_imu) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d bias = filter ? filter->ins_state().gyro_bias : gyro_bias;
  return last_imu->angular_velocity - bias;
}

void Navigator::Impl::process_imu(const ImuSample& sample) {
  SensorHealth& h = latest.health[index(Sensor::kImu)];
  if (last_imu && sample.time > last_imu->time)
    R_gyro = R_gyro * SO3::exp((sample.angular_velocity - gyro_bias) * (sample.time - last_imu->time));
  if (!last_imu || sample.time > last_imu->time) last_imu = sample;
  h.last_time = sample.time;
  if (!filter) return;
  if (!filter->add_imu(sample).ok()) ++h.refused;
  const Time t = filter->ins_state().time;
  // the wheel odometry's fixes measure the sideways speed in the wheel base's axes while it runs
  const std::optional<Time>& odometry_time = latest.health[index(Sensor::kOdometry)].last_time;
  const bool odometry_running = config.use_odometry && odometry_time && t - *odometry_time <= config.silence_timeout;
  if (config.nonholonomic_rate > 0.0 && !odometry_running &&
      (!last_nonholonomic || t - *last_nonholonomic >= 1.0 / config.nonholonomic_rate)) {
    (void)filter->add_nonholonomic(t);
    last_nonholonomic = t;
  }
  emit(filter->ins_state().time, filter->state());
}

// The fused state's position and attitude σ (largest axis) at its latest epoch.
std::pair<double, double> Navigator::Impl::fused_sigmas() const {
  const Eigen::MatrixXd P = filter->covariance();
  const fusion::InsLayout& layout = filter->layout();
  Eigen::MatrixXd Pp(layout.axes(), layout.axes());
  for (int i = 0; i < layout.axes(); ++i)
    for (int j = 0; j < layout.axes(); ++j) Pp(i, j) = P(layout.position[i], layout.position[j]);
  return {largest_sigma(Pp), largest_sigma(P.block(layout.attitude, layout.attitude, 3, 3))};
}

// The odometry's guess for a scan at t: its own last pose moved by the fused INS's motion since
// then (the INS after the last scan's update to its prediction now), so the odometry stays in its
// own map's frame, whose small offset from the fused frame the INS does not know; the twist over
// the sweep (body velocity and bias-corrected rate); and the σ the INS gained since the last scan,
// which sets the width of a re-localisation (seconds of dead reckoning after a gap).
std::optional<lidar::MotionPrediction> Navigator::Impl::predict_scan(Time t) const {
  if (!filter || !config.closed_loop || !last_imu || !scan_anchor) return std::nullopt;
  const ins::InsState s = filter->estimate_at(t);
  const SE3 T_nav_body(s.R_nav_body, s.p_nav);
  lidar::MotionPrediction p;
  p.T_world_body = scan_anchor->T_odometry * scan_anchor->T_ins.inverse() * T_nav_body;
  Vector6d twist;
  twist << s.R_nav_body.inverse() * s.v_nav, body_rate();
  p.twist_body = twist;
  const auto [sigma_p, sigma_r] = fused_sigmas();
  p.position_sigma = std::sqrt(std::max(sigma_p * sigma_p - scan_anchor->position_variance, 0.0));
  p.rotation_sigma = std::sqrt(std::max(sigma_r * sigma_r - scan_anchor->rotation_variance, 0.0));
  return p;
}

// After a scan: the odometry's pose and the fused INS (after the scan's update) at its time.
void Navigator::Impl::anchor_scan(const lidar::OdometryResult& r) {
  if (!filter || !last_imu) return;
  const ins::InsState s = filter->estimate_at(r.time);
  const auto [sigma_p, sigma_r] = fused_sigmas();
  scan_anchor = ScanAnchor{r.T_world_body, SE3(s.R_nav_body, s.p_nav), sigma_p * sigma_p, sigma_r * sigma_r};
}

void Navigator::Impl::process_scan(const LidarScan& scan) {
  SensorHealth& h = latest.health[index(Sensor::kLidar)];
  const double cpu0 = thread_cpu_seconds();
  const LidarStep step = lidar->process(scan, predict_scan(lidar->reference_time(scan)));
  const lidar::OdometryResult& r = step.result;
  h.last_time = scan.time;
  h.message = r.status;
  lost[index(Sensor::kLidar)] = !r.valid;
  if (!r.valid) ++stats.lidar_failures;
  if (r.outcome == lidar::OdometryOutcome::kRelocalised || r.outcome == lidar::OdometryOutcome::kRelocalisedGlobal)
    ++stats.lidar_relocalisations;
  if (r.outcome == lidar::OdometryOutcome::kTrackedByIcp) ++stats.lidar_icp_only;
  if (r.valid) {
    previous_lidar = last_lidar;
    last_lidar = r;
  }
  if (filter && step.fix) note_fix(Sensor::kLidar, filter->add_lidar(*step.fix));
  anchor_scan(r);
  stats.scan_seconds.push_back(thread_cpu_seconds() - cpu0);
  if (config.output == PoseSource::kLidarOdometry && r.valid) {
    NavState s;
    s.time = r.time;
    s.T_world_body = r.T_world_body;
    s.v_world = r.velocity_world;
    emit(r.time, s);
  }
}

// The camera's rotation since the previous image: from the fused attitude when fusing, else from
// the gyro integrated with the alignment's bias.
std::optional<SO3> Navigator::Impl::camera_rotation(Time t) {
  if (!config.use_imu || !last_imu) return std::nullopt;
  const SO3 R_bc = rig.T_body_camera->rotation();
  std::optional<SO3> out;
  if (filter) {
    const SO3 R_nav_cam = filter->estimate_at(t).R_nav_body * R_bc;
    if (R_nav_cam_previous) out = R_nav_cam_previous->inverse() * R_nav_cam;
    R_nav_cam_previous = R_nav_cam;
  } else {
    out = R_bc.inverse() * R_gyro * R_bc;
  }
  R_gyro = SO3();
  return out;
}

// The metric body pose at t: the fused state, else the LiDAR odometry extrapolated from its last
// two results, else nothing.
std::optional<SE3> Navigator::Impl::metric_reference(Time t) const {
  if (filter) {
    const ins::InsState s = filter->estimate_at(t);
    return SE3(s.R_nav_body, s.p_nav);
  }
  if (!last_lidar) return std::nullopt;
  if (!previous_lidar || !(last_lidar->time > previous_lidar->time)) return last_lidar->T_world_body;
  const double u = (t - previous_lidar->time) / (last_lidar->time - previous_lidar->time);
  return SE3::interpolate(previous_lidar->T_world_body, last_lidar->T_world_body, std::min(u, 2.0));
}

void Navigator::Impl::process_frame(const CameraFrame& frame) {
  SensorHealth& h = latest.health[index(Sensor::kCamera)];
  h.last_time = frame.time;
  const double cpu0 = thread_cpu_seconds();
  const std::optional<SO3> rotation = camera_rotation(frame.time);
  const VisualStep step = visual->process(frame, rotation, metric_reference(frame.time), body_rate());
  const vision::FrameResult& f = step.frame;
  h.message = f.status();
  lost[index(Sensor::kCamera)] = !f.tracking_ok();
  ++stats.visual_frames;
  if (f.tracking_ok()) ++stats.visual_tracked;
  if (step.new_segment) ++stats.visual_segments;
  if (filter && step.fix) {
    if (step.fix->tracking_ok) ++stats.visual_fixes;
    note_fix(Sensor::kCamera, filter->add_visual(*step.fix));
    if (filter->visual_scale_failed()) visual->remeasure_scale();
  }
  stats.frame_seconds.push_back(thread_cpu_seconds() - cpu0);
  if (config.output == PoseSource::kVisualOdometry && step.T_nav_body) {
    NavState s;
    s.time = frame.time;
    s.T_world_body = *step.T_nav_body;
    emit(frame.time, s);
  }
}

void Navigator::Impl::note_fix(Sensor sensor, const fusion::FixReport& report) {
  const std::optional<fusion::SubFilterKind> kind = sub_filter(sensor);
  if (kind && report.outcome == fusion::FixOutcome::kMonitored) ++stats.excluded_fixes[fusion::index(*kind)];
  if (sensor == Sensor::kOdometry || sensor == Sensor::kGnss) {
    latest.health[index(sensor)].message = outcome_text(report.outcome);
  }
}

// The twist of the wheel base moved to the IMU (body axes): v_b = R_bo v_o − ω_b × t_bo, with the
// bias-corrected gyro rate; the twist covariance turned into body axes.
void Navigator::Impl::process_odometry(const io::OdometrySample& odometry) {
  latest.health[index(Sensor::kOdometry)].last_time = odometry.time;
  if (!filter) return;
  const SE3 T_bo = rig.T_body_odometry.value_or(SE3());
  const Eigen::Matrix3d R_bo = T_bo.rotation().matrix();
  fusion::OdometryFix fix;
  fix.time = odometry.time;
  fix.velocity = R_bo * odometry.linear_velocity - body_rate().cross(T_bo.translation());
  fix.up_body = R_bo.col(2);
  const Eigen::Matrix3d cov = odometry.twist_covariance.topLeftCorner<3, 3>();
  if (cov.allFinite() && cov.diagonal().minCoeff() > 0.0) fix.covariance = R_bo * cov * R_bo.transpose();
  note_fix(Sensor::kOdometry, filter->add_odometry(fix));
}

void Navigator::Impl::process_gnss(const io::GnssFix& fix) {
  SensorHealth& h = latest.health[index(Sensor::kGnss)];
  h.last_time = fix.time;
  if (!filter) return;
  const ins::InsState s = filter->ins_state_at(fix.time);
  const Eigen::Vector3d lever = rig.T_body_gnss ? rig.T_body_gnss->translation() : Eigen::Vector3d::Zero();
  std::optional<fusion::GnssPositionFix> nav = gnss_frame.convert(fix, s.p_nav + s.R_nav_body * lever);
  if (!nav) {
    ++stats.gnss_held;
    h.message =
        "held until the GNSS frame is tied (" + std::to_string(config.gnss_alignment_distance) + " m of motion)";
    return;
  }
  stats.gnss_frame_yaw = gnss_frame.yaw();
  nav->lever_arm_body = lever;
  note_fix(Sensor::kGnss, filter->add_gnss(*nav));
}

// The AHRS's attitude in the navigation frame, R_nav_ref R_ref_imu, at up to imu_orientation_rate.
void Navigator::Impl::process_orientation(const io::ImuOrientation& orientation) {
  const bool gnss_seen = config.use_gnss && latest.health[index(Sensor::kGnss)].last_time.has_value();
  const bool aiding = config.imu_orientation == ImuOrientationUse::kAiding ||
                      (config.imu_orientation == ImuOrientationUse::kAidingWithoutGnss && !gnss_seen);
  if (!filter || !aiding || !last_imu) return;
  // 0.9: a message stamped a little early (jitter of the stamps) still counts at the full rate
  if (last_attitude && orientation.time - *last_attitude < 0.9 / config.imu_orientation_rate) return;
  if (!R_nav_ref) {
    const double yaw_ins = to_euler_zyx(filter->ins_state_at(orientation.time).R_nav_body).yaw;
    const double yaw_imu = to_euler_zyx(orientation.R_ref_imu).yaw;
    R_nav_ref = from_euler_zyx(EulerZYX{yaw_ins - yaw_imu, 0.0, 0.0});
  }
  fusion::AttitudeFix fix;
  fix.time = orientation.time;
  fix.R_nav_body = *R_nav_ref * orientation.R_ref_imu;
  const Eigen::Matrix3d cov = orientation.covariance;
  if (cov.allFinite() && cov.diagonal().minCoeff() > 0.0) fix.covariance = cov;
  const fusion::FixReport report = filter->add_attitude(fix);
  if (report.outcome == fusion::FixOutcome::kUpdated) last_attitude = orientation.time;
}

void Navigator::Impl::update_health() {
  for (Sensor sensor : kAllSensors) {
    const std::size_t i = index(sensor);
    SensorHealth& h = latest.health[i];
    if (h.state == SensorState::kUnused) continue;
    if (!h.last_time) {
      h.state = SensorState::kWaiting;
    } else if (now - *h.last_time > (sensor == Sensor::kGnss ? config.gnss_silence_timeout : config.silence_timeout)) {
      h.state = SensorState::kSilent;
    } else if (lost[i]) {
      h.state = SensorState::kLost;
    } else if (sensor == Sensor::kGnss && filter &&
               filter->health(fusion::SubFilterKind::kGnss) == fusion::Health::kNotStarted) {
      h.state = SensorState::kWaiting;  // fixes held until the GNSS frame is tied
    } else if (const std::optional<fusion::SubFilterKind> kind = sub_filter(sensor);
               filter && kind && filter->health(*kind) != fusion::Health::kHealthy) {
      h.state = SensorState::kExcluded;
    } else {
      h.state = SensorState::kHealthy;
    }
  }
}

void Navigator::Impl::emit(Time t, const NavState& state) {
  latest.time = t;
  latest.state = state;
  latest.state.time = t;
  latest.state.angular_velocity_body = body_rate();
  if (config.reported_frame == ReportedFrame::kWheelBase && rig.T_body_odometry) {
    // the wheel base's pose and velocity: T_wo = T_wb T_bo, v_o = v_b + R_wb (ω × t_bo)
    const SE3& T_bo = *rig.T_body_odometry;
    latest.state.v_world += state.T_world_body.rotation() * body_rate().cross(T_bo.translation());
    latest.state.T_world_body = state.T_world_body * T_bo;
    latest.state.angular_velocity_body = T_bo.rotation().inverse() * body_rate();
  }
  if (config.output_covariance && filter) latest.covariance = filter->covariance();
  update_health();
  ++stats.outputs;
  if (on_output) on_output(latest);
}

Navigator::Navigator(const NavigatorConfig& config, const SensorRig& rig, const NavigatorStart& start)
    : impl_(std::make_unique<Impl>(config, rig, start)) {}

Navigator::~Navigator() = default;

AddResult Navigator::add(const ImuSample& sample) {
  const double cpu0 = thread_cpu_seconds();
  AddResult r = impl_->offer(Sensor::kImu, sample.time, sample);
  impl_->stats.seconds += thread_cpu_seconds() - cpu0;
  return r;
}

AddResult Navigator::add(LidarScan scan) {
  const double cpu0 = thread_cpu_seconds();
  const Time key = impl_->lidar ? impl_->lidar->reference_time(scan) : scan.time;
  // the next scan's sweep starts after this one's ends: the LiDAR has passed its end
  const Time passed = impl_->lidar ? impl_->lidar->sweep_end(scan) : key;
  AddResult r = impl_->offer(Sensor::kLidar, key, std::move(scan), passed);
  impl_->stats.seconds += thread_cpu_seconds() - cpu0;
  return r;
}

AddResult Navigator::add(CameraFrame frame) {
  const double cpu0 = thread_cpu_seconds();
  AddResult r;
  const auto& camera = impl_->rig.camera;
  if (impl_->visual && camera &&
      (frame.width != camera->width || frame.height != camera->height ||
       frame.pixels.size() != static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height))) {
    ++impl_->latest.health[index(Sensor::kCamera)].received;
    ++impl_->latest.health[index(Sensor::kCamera)].refused;
    r = AddResult{AddOutcome::kBadData, "camera: image of " + std::to_string(frame.width) + "x" +
                                            std::to_string(frame.height) + " does not fit the camera's " +
                                            std::to_string(camera->width) + "x" + std::to_string(camera->height)};
  } else {
    const Time key = frame.time;
    r = impl_->offer(Sensor::kCamera, key, std::move(frame));
  }
  impl_->stats.seconds += thread_cpu_seconds() - cpu0;
  return r;
}

AddResult Navigator::add(const io::OdometrySample& odometry) {
  const double cpu0 = thread_cpu_seconds();
  AddResult r;
  if (!odometry.linear_velocity.allFinite() || !odometry.twist_covariance.allFinite()) {
    ++impl_->latest.health[index(Sensor::kOdometry)].received;
    ++impl_->latest.health[index(Sensor::kOdometry)].refused;
    r = AddResult{AddOutcome::kBadData,
                  "odometry: velocity or its covariance is not finite at t = " + std::to_string(odometry.time) + " s"};
  } else {
    r = impl_->offer(Sensor::kOdometry, odometry.time, odometry);
  }
  impl_->stats.seconds += thread_cpu_seconds() - cpu0;
  return r;
}

AddResult Navigator::add(const io::GnssFix& fix) {
  const double cpu0 = thread_cpu_seconds();
  AddResult r;
  const bool finite = std::isfinite(fix.latitude_deg) && std::isfinite(fix.longitude_deg) &&
                      std::isfinite(fix.altitude_m) && fix.position_covariance.allFinite();
  if (!finite || fix.status == io::GnssFix::Status::no_fix) {
    ++impl_->latest.health[index(Sensor::kGnss)].received;
    ++impl_->latest.health[index(Sensor::kGnss)].refused;
    r = AddResult{AddOutcome::kBadData, std::string("gnss: ") + (finite ? "no fix" : "position not finite") +
                                            " at t = " + std::to_string(fix.time) + " s"};
  } else {
    r = impl_->offer(Sensor::kGnss, fix.time, fix);
  }
  impl_->stats.seconds += thread_cpu_seconds() - cpu0;
  return r;
}

AddResult Navigator::add(const io::ImuOrientation& orientation) {
  const double cpu0 = thread_cpu_seconds();
  AddResult r;
  if (impl_->config.imu_orientation == ImuOrientationUse::kUnused) {
    r = AddResult{AddOutcome::kUnusedSensor, "imu: orientation not used by this configuration"};
  } else if (!orientation.R_ref_imu.quaternion().coeffs().allFinite() || !orientation.covariance.allFinite()) {
    r = AddResult{AddOutcome::kBadData,
                  "imu: orientation not finite at t = " + std::to_string(orientation.time) + " s"};
  } else {
    r = impl_->offer(Sensor::kImu, orientation.time, orientation);  // counted with the IMU's messages
  }
  impl_->stats.seconds += thread_cpu_seconds() - cpu0;
  return r;
}

AddResult Navigator::add(const fusion::LocalSolution& solution) {
  const double cpu0 = thread_cpu_seconds();
  AddResult r;
  fusion::FederatedNavigator* filter = impl_->filter.get();
  if (!filter || filter->config().role != fusion::FederationRole::kMainFilter) {
    r = AddResult{AddOutcome::kUnusedSensor, "local solution: this navigator is not a federation's main filter"};
  } else if (const fusion::FixReport report = filter->add_local_solution(solution);
             report.outcome != fusion::FixOutcome::kUpdated && report.outcome != fusion::FixOutcome::kMonitored &&
             report.outcome != fusion::FixOutcome::kQueued) {
    r = AddResult{AddOutcome::kBadData, std::string("local solution of ") + fusion::to_string(solution.id) + ": " +
                                            outcome_text(report.outcome)};
  }
  impl_->stats.seconds += thread_cpu_seconds() - cpu0;
  return r;
}

AddResult Navigator::add(const fusion::FusionReset& reset) {
  const double cpu0 = thread_cpu_seconds();
  AddResult r;
  fusion::FederatedNavigator* filter = impl_->filter.get();
  if (!filter || filter->config().role != fusion::FederationRole::kSubFilter) {
    r = AddResult{AddOutcome::kUnusedSensor, "fusion reset: this navigator is not a federation's sub-filter"};
  } else if (!filter->add_fusion_reset(reset)) {
    r = AddResult{AddOutcome::kBadData, "fusion reset " + std::to_string(reset.sequence) +
                                            ": not finite, already applied, or older than remote_horizon"};
  }
  impl_->stats.seconds += thread_cpu_seconds() - cpu0;
  return r;
}

std::vector<fusion::FusionReset> Navigator::take_fusion_resets() {
  return impl_->filter ? impl_->filter->take_fusion_resets() : std::vector<fusion::FusionReset>{};
}

std::vector<fusion::LocalSolution> Navigator::take_local_solutions() {
  return impl_->filter ? impl_->filter->take_local_solutions() : std::vector<fusion::LocalSolution>{};
}

void Navigator::flush() {
  const double cpu0 = thread_cpu_seconds();
  impl_->drain(true);
  impl_->stats.seconds += thread_cpu_seconds() - cpu0;
}

void Navigator::set_output(std::function<void(const NavigatorOutput&)> callback) {
  impl_->on_output = std::move(callback);
}

const NavigatorOutput& Navigator::latest() const { return impl_->latest; }
const SensorHealth& Navigator::health(Sensor sensor) const { return impl_->latest.health[index(sensor)]; }
const NavigatorStats& Navigator::stats() const { return impl_->stats; }
const NavigatorConfig& Navigator::config() const { return impl_->config; }
const fusion::FederatedNavigator* Navigator::filter() const { return impl_->filter.get(); }
std::optional<double> Navigator::visual_scale() const { return impl_->visual ? impl_->visual->scale() : std::nullopt; }

}  // namespace fednav::pipeline
