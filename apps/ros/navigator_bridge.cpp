// The node's navigator: `fednav run`'s method configuration on the sensors file's rig and IMU
// figures, in an OnlineNavigator; its outputs turned into the frames of nav_msgs/Odometry.
#include "navigator_bridge.hpp"

#include <fednav/core/error.hpp>
#include <fednav/fusion/state_layout.hpp>
#include <fednav/pipeline/config_yaml.hpp>
#include <fednav/pipeline/methods.hpp>
#include <fednav/pipeline/online_navigator.hpp>
#include <fednav/pipeline/run.hpp>

#include <cmath>
#include <limits>

namespace fednav::ros_node {
namespace {

// The sensors the node subscribes to, in the order of its reports (the navigator's first three;
// it does not take wheel odometry or GNSS).
constexpr std::array<pipeline::Sensor, 3> kNodeSensors{pipeline::Sensor::kImu, pipeline::Sensor::kLidar,
                                                       pipeline::Sensor::kCamera};

pipeline::SensorRig rig_of(const io::SensorsInfo& s) {
  pipeline::SensorRig rig;
  if (s.lidar) rig.T_body_lidar = s.lidar->T_body_sensor;
  if (s.camera) {
    rig.T_body_camera = s.camera->T_body_sensor;
    vision::PinholeCamera camera;
    camera.width = s.camera->width, camera.height = s.camera->height;
    camera.fx = s.camera->fx, camera.fy = s.camera->fy, camera.cx = s.camera->cx, camera.cy = s.camera->cy;
    camera.distortion = s.camera->distortion;
    rig.camera = camera;
  }
  return rig;
}

// The node's part of the federation (BridgeSettings::role) of the one-process configuration.
pipeline::NavigatorConfig member_config(const pipeline::NavigatorConfig& whole, const std::string& role) {
  using fusion::FederationRole;
  if (role == "whole") return whole;
  if (whole.filter.mode == fusion::MainFilterMode::kCentralized)
    throw Error("role '" + role + "': the centralised EKF is one filter, it runs as role whole");
  if (role == "main") return pipeline::federation_member(whole, FederationRole::kMainFilter);
  if (role == "lidar" && whole.use_lidar)
    return pipeline::federation_member(whole, FederationRole::kSubFilter, pipeline::Sensor::kLidar);
  if (role == "camera" && whole.use_camera)
    return pipeline::federation_member(whole, FederationRole::kSubFilter, pipeline::Sensor::kCamera);
  throw Error("role '" + role + "': one of whole, main, lidar, camera, with that sensor in the sensors file and used");
}

pipeline::OnlineNavigatorConfig online_config(const BridgeSettings& b, const io::SensorsInfo& sensors) {
  if (!sensors.imu) throw Error(b.sensors_file + ": no imu0 entry (the node needs the IMU)");
  pipeline::RunConfig run = b.config_file.empty() ? pipeline::RunConfig{} : pipeline::read_run_config(b.config_file);
  pipeline::apply_imu_info(*sensors.imu, run.navigator.filter);
  const pipeline::Method method = pipeline::parse_methods(b.method).at(0);
  if (!pipeline::is_filter(method) && method != pipeline::Method::kLidarIns)
    throw Error("method '" + b.method + "': the node runs a fused method (federated, lidar-ins, centralized, ...)");
  const bool lidar = b.use_lidar && sensors.lidar.has_value();
  const bool camera = b.use_camera && sensors.camera.has_value();
  std::string why;
  const auto navigator = pipeline::method_config(method, run, true, lidar, camera, why);
  if (!navigator) throw Error("method '" + b.method + "' cannot run: " + why);
  pipeline::OnlineNavigatorConfig c;
  c.navigator = member_config(*navigator, b.role);
  c.navigator.output_covariance = true;
  if (b.max_latency) c.navigator.max_latency = *b.max_latency;
  c.navigator.sensors_in_order = b.sensors_in_order;
  c.still.gravity = sensors.imu->gravity;
  c.start_position = b.start_position;
  c.start_yaw = b.start_yaw;
  c.tie_window = b.tie_window;
  return c;
}

int level_of(pipeline::SensorState s) {
  switch (s) {
    case pipeline::SensorState::kUnused:
    case pipeline::SensorState::kHealthy:
      return 0;
    case pipeline::SensorState::kExcluded:
      return 2;
    default:
      return 1;  // waiting, silent, lost
  }
}

SensorReport report_of(pipeline::Sensor sensor, const pipeline::SensorHealth& h) {
  SensorReport r;
  r.name = pipeline::to_string(sensor);
  r.state = pipeline::to_string(h.state);
  r.level = level_of(h.state);
  r.received = h.received, r.refused = h.refused;
  r.last_time = h.last_time;
  r.message = h.message;
  return r;
}

// Covariance blocks of the INS errors (fusion::InsLayout) as ROS's 6x6 row-major.
void fill(std::array<double, 36>& out, const Eigen::MatrixXd& P, const std::array<int, 6>& index,
          const Eigen::Matrix3d& R_out_nav) {
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      if (index[i] >= 0 && index[j] >= 0) C(i, j) = P(index[i], index[j]);
  Eigen::Matrix<double, 6, 6> T = Eigen::Matrix<double, 6, 6>::Identity();
  T.topLeftCorner<3, 3>() = R_out_nav;
  C = T * C * T.transpose();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) out[static_cast<std::size_t>(6 * i + j)] = C(i, j);
}

NavigationStateData data_of(const ins::InsState& s) {
  NavigationStateData d;
  d.time = s.time;
  const Eigen::Quaterniond q = s.R_nav_body.quaternion();
  for (int k = 0; k < 3; ++k) {
    d.position[k] = s.p_nav[k], d.velocity[k] = s.v_nav[k];
    d.accel_bias[k] = s.accel_bias[k], d.gyro_bias[k] = s.gyro_bias[k];
  }
  d.orientation = {q.x(), q.y(), q.z(), q.w()};
  return d;
}

// Not normalised: a bad quaternion stays bad, and the filter refuses the state as not finite.
ins::InsState state_of(const NavigationStateData& d) {
  ins::InsState s;
  s.time = d.time;
  s.p_nav = Eigen::Vector3d(d.position.data());
  s.v_nav = Eigen::Vector3d(d.velocity.data());
  s.accel_bias = Eigen::Vector3d(d.accel_bias.data());
  s.gyro_bias = Eigen::Vector3d(d.gyro_bias.data());
  const Eigen::Quaterniond q(d.orientation[3], d.orientation[0], d.orientation[1], d.orientation[2]);
  const double norm = q.norm();
  s.R_nav_body = std::isfinite(norm) && norm > 0.5 && norm < 1.5
                     ? SO3(q.normalized())
                     : SO3(Eigen::Quaterniond(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, 0.0));
  return s;
}

std::vector<double> row_major(const Eigen::MatrixXd& P) {
  std::vector<double> out(static_cast<std::size_t>(P.size()));
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(out.data(), P.rows(), P.cols()) =
      P;
  return out;
}

// A square matrix from its rows; empty when the size is not a square's.
Eigen::MatrixXd matrix_of(const std::vector<double>& v) {
  const auto n = static_cast<Eigen::Index>(std::llround(std::sqrt(static_cast<double>(v.size()))));
  if (n * n != static_cast<Eigen::Index>(v.size())) return {};
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(v.data(), n, n);
}

LocalSolutionData data_of(const fusion::LocalSolution& s) {
  LocalSolutionData d;
  d.sub_filter = static_cast<int>(fusion::index(s.id));
  d.time = s.time;
  d.state = data_of(s.state), d.prior_state = data_of(s.prior_state);
  d.covariance = row_major(s.P), d.prior_covariance = row_major(s.prior_P);
  d.innovation_ratio = s.innovation_ratio, d.innovation_scale = s.innovation_scale;
  d.health = static_cast<int>(s.health);
  d.last_reset = s.last_reset;
  return d;
}

std::optional<fusion::LocalSolution> solution_of(const LocalSolutionData& d) {
  if (d.sub_filter < 0 || d.sub_filter >= static_cast<int>(fusion::kSubFilterCount) || d.health < 0 || d.health > 3)
    return std::nullopt;
  fusion::LocalSolution s;
  s.id = fusion::kSubFilterKinds[static_cast<std::size_t>(d.sub_filter)];
  s.time = d.time;
  s.state = state_of(d.state), s.prior_state = state_of(d.prior_state);
  s.P = matrix_of(d.covariance), s.prior_P = matrix_of(d.prior_covariance);
  s.innovation_ratio = d.innovation_ratio, s.innovation_scale = d.innovation_scale;
  s.health = static_cast<fusion::Health>(d.health);
  s.last_reset = d.last_reset;
  return s;
}

FusionResetData data_of(const fusion::FusionReset& r) {
  FusionResetData d;
  d.sequence = r.sequence;
  d.time = r.time;
  d.state = data_of(r.state);
  d.covariance = row_major(r.P);
  for (std::size_t k = 0; k < fusion::kSubFilterCount; ++k) {
    d.beta[k] = r.beta[k];
    d.health[k] = static_cast<int>(r.health[k]);
  }
  d.reset = r.reset;
  return d;
}

std::optional<fusion::FusionReset> reset_of(const FusionResetData& d) {
  fusion::FusionReset r;
  r.sequence = d.sequence;
  r.time = d.time;
  r.state = state_of(d.state);
  r.P = matrix_of(d.covariance);
  for (std::size_t k = 0; k < fusion::kSubFilterCount; ++k) {
    if (d.health[k] < 0 || d.health[k] > 3) return std::nullopt;
    r.beta[k] = d.beta[k];
    r.health[k] = static_cast<fusion::Health>(d.health[k]);
  }
  r.reset = d.reset;
  return r;
}

}  // namespace

struct NavigatorBridge::Impl {
  io::SensorsInfo sensors;
  fusion::InsLayout layout;
  std::unique_ptr<pipeline::OnlineNavigator> online;
  std::function<void(const PoseReport&)> output;
  std::function<void(const LocalSolutionData&)> solutions_out;
  std::function<void(const FusionResetData&)> resets_out;
  bool main_filter = false;
  std::array<std::optional<double>, 2> last_solution;  // main filter: data s of each sub-filter's latest
  std::array<std::size_t, 2> solutions{};
  double latest_output = 0.0;  // data s

  // The main filter's view of a remote sub-filter (0 LiDAR, 1 VO) as a sensor report.
  [[nodiscard]] SensorReport remote_report(std::size_t k) const;

  void on_output(const pipeline::NavigatorOutput& out);
  // Hands on the federation's messages made by the last call.
  void forward();
};

SensorReport NavigatorBridge::Impl::remote_report(std::size_t k) const {
  SensorReport r;
  r.name = k == 0 ? "lidar" : "camera";
  r.received = solutions[k];
  r.last_time = last_solution[k];
  const pipeline::Navigator* nav = online->navigator();
  const fusion::Health h = nav ? nav->filter()->health(fusion::kSubFilterKinds[k]) : fusion::Health::kNotStarted;
  // silent: no solution for a second of data while the main filter runs on
  constexpr double kSilence = 1.0;
  const bool silent = last_solution[k] && latest_output - *last_solution[k] > kSilence;
  r.state = !last_solution[k] ? "waiting" : silent ? "silent" : h == fusion::Health::kHealthy ? "healthy" : "excluded";
  r.level = r.state == "healthy" ? 0 : r.state == "excluded" ? 2 : 1;
  r.message = "sub-filter " + fusion::to_string(h) + ", " + std::to_string(solutions[k]) + " solutions";
  return r;
}

void NavigatorBridge::Impl::forward() {
  for (const fusion::LocalSolution& s : online->take_local_solutions())
    if (solutions_out) solutions_out(data_of(s));
  for (const fusion::FusionReset& r : online->take_fusion_resets())
    if (resets_out) resets_out(data_of(r));
}

void NavigatorBridge::Impl::on_output(const pipeline::NavigatorOutput& out) {
  latest_output = out.time;
  if (!output) return;
  PoseReport r;
  r.time = out.time;
  const SE3& T = out.state.T_world_body;
  r.position = T.translation();
  r.orientation = T.rotation().quaternion();
  const Eigen::Matrix3d R_nav_body = T.rotation().matrix();
  r.velocity_body = R_nav_body.transpose() * out.state.v_world;
  r.angular_velocity_body = out.state.angular_velocity_body;
  const Eigen::MatrixXd& P = out.covariance;
  if (P.rows() >= layout.size) {
    auto at = [](const std::vector<int>& v, std::size_t k) { return k < v.size() ? v[k] : -1; };
    fill(r.pose_covariance, P,
         {at(layout.position, 0), at(layout.position, 1), at(layout.position, 2), layout.attitude, layout.attitude + 1,
          layout.attitude + 2},
         Eigen::Matrix3d::Identity());
    fill(r.twist_covariance, P, {at(layout.velocity, 0), at(layout.velocity, 1), at(layout.velocity, 2), -1, -1, -1},
         R_nav_body.transpose());
  }
  for (std::size_t k = 0; k < kNodeSensors.size(); ++k) {
    const pipeline::Sensor s = kNodeSensors[k];
    r.sensors[k] = k > 0 && main_filter ? remote_report(k - 1) : report_of(s, out.health[pipeline::index(s)]);
  }
  output(r);
}

NavigatorBridge::NavigatorBridge(const BridgeSettings& settings) : impl_(std::make_unique<Impl>()) {
  if (settings.sensors_file.empty())
    throw Error("no sensors file: set the parameter ~sensors to a fednav sensors.yaml");
  impl_->sensors = io::read_sensors_yaml(settings.sensors_file);
  const pipeline::OnlineNavigatorConfig config = online_config(settings, impl_->sensors);
  impl_->layout = fusion::make_ins_layout(config.navigator.filter.error_model);
  impl_->main_filter = config.navigator.filter.role == fusion::FederationRole::kMainFilter;
  impl_->online = std::make_unique<pipeline::OnlineNavigator>(config, rig_of(impl_->sensors));
  impl_->online->set_output([impl = impl_.get()](const pipeline::NavigatorOutput& out) { impl->on_output(out); });
}

NavigatorBridge::~NavigatorBridge() = default;

namespace {
std::optional<std::string> reason(const pipeline::AddResult& r) {
  if (r.accepted()) return std::nullopt;
  return r.message;
}
}  // namespace

std::optional<std::string> NavigatorBridge::add(const ImuSample& sample) {
  const auto r = reason(impl_->online->add(sample));
  impl_->forward();
  return r;
}
std::optional<std::string> NavigatorBridge::add(LidarScan scan) {
  const auto r = reason(impl_->online->add(std::move(scan)));
  impl_->forward();
  return r;
}
std::optional<std::string> NavigatorBridge::add(CameraFrame frame) {
  const auto r = reason(impl_->online->add(std::move(frame)));
  impl_->forward();
  return r;
}
std::optional<std::string> NavigatorBridge::add(const LocalSolutionData& solution) {
  const std::optional<fusion::LocalSolution> s = solution_of(solution);
  if (!s) return "local solution: unknown sub-filter or health";
  const auto r = reason(impl_->online->add(*s));
  if (!r && solution.sub_filter < 2) {
    const auto k = static_cast<std::size_t>(solution.sub_filter);
    ++impl_->solutions[k];
    impl_->last_solution[k] = solution.time;
  }
  impl_->forward();
  return r;
}
std::optional<std::string> NavigatorBridge::add(const FusionResetData& reset) {
  const std::optional<fusion::FusionReset> f = reset_of(reset);
  if (!f) return "fusion reset: unknown health";
  const auto r = reason(impl_->online->add(*f));
  impl_->forward();
  return r;
}

void NavigatorBridge::set_federation_output(std::function<void(const LocalSolutionData&)> solutions,
                                            std::function<void(const FusionResetData&)> resets) {
  impl_->solutions_out = std::move(solutions);
  impl_->resets_out = std::move(resets);
}
void NavigatorBridge::add_start_reference(double time, const Eigen::Vector3d& position,
                                          const Eigen::Quaterniond& orientation) {
  NavState s;
  s.time = time;
  s.T_world_body = SE3(SO3(orientation), position);
  impl_->online->add_start_reference(s);
}

void NavigatorBridge::flush() {
  impl_->online->flush();
  impl_->forward();
}

void NavigatorBridge::set_output(std::function<void(const PoseReport&)> callback) {
  impl_->output = std::move(callback);
}

void NavigatorBridge::set_refusal(std::function<void(int, const std::string&)> callback) {
  impl_->online->set_refusal([callback = std::move(callback)](pipeline::Sensor s, const pipeline::AddResult& r) {
    callback(static_cast<int>(s), r.message);
  });
}

const io::SensorsInfo& NavigatorBridge::sensors() const { return impl_->sensors; }
bool NavigatorBridge::running() const { return impl_->online->phase() == pipeline::OnlinePhase::kRunning; }
std::string NavigatorBridge::status() const { return impl_->online->status(); }

std::array<SensorReport, 3> NavigatorBridge::health() const {
  std::array<SensorReport, 3> out;
  const pipeline::Navigator* nav = impl_->online->navigator();
  for (std::size_t k = 0; k < kNodeSensors.size(); ++k) {
    pipeline::SensorHealth h;
    h.state = pipeline::SensorState::kWaiting;
    out[k] = k > 0 && impl_->main_filter ? impl_->remote_report(k - 1)
                                         : report_of(kNodeSensors[k], nav ? nav->health(kNodeSensors[k]) : h);
  }
  return out;
}

}  // namespace fednav::ros_node
