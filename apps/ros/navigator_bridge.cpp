// The node's navigator: `fednav run`'s method configuration on the sensors file's rig and IMU
// figures, in an OnlineNavigator; its outputs turned into the frames of nav_msgs/Odometry.
#include "navigator_bridge.hpp"

#include <fednav/core/error.hpp>
#include <fednav/fusion/state_layout.hpp>
#include <fednav/pipeline/config_yaml.hpp>
#include <fednav/pipeline/methods.hpp>
#include <fednav/pipeline/online_navigator.hpp>
#include <fednav/pipeline/run.hpp>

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
  c.navigator = *navigator;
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

}  // namespace

struct NavigatorBridge::Impl {
  io::SensorsInfo sensors;
  fusion::InsLayout layout;
  std::unique_ptr<pipeline::OnlineNavigator> online;
  std::function<void(const PoseReport&)> output;

  void on_output(const pipeline::NavigatorOutput& out) const;
};

void NavigatorBridge::Impl::on_output(const pipeline::NavigatorOutput& out) const {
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
    r.sensors[k] = report_of(s, out.health[pipeline::index(s)]);
  }
  output(r);
}

NavigatorBridge::NavigatorBridge(const BridgeSettings& settings) : impl_(std::make_unique<Impl>()) {
  if (settings.sensors_file.empty())
    throw Error("no sensors file: set the parameter ~sensors to a fednav sensors.yaml");
  impl_->sensors = io::read_sensors_yaml(settings.sensors_file);
  const pipeline::OnlineNavigatorConfig config = online_config(settings, impl_->sensors);
  impl_->layout = fusion::make_ins_layout(config.navigator.filter.error_model);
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

std::optional<std::string> NavigatorBridge::add(const ImuSample& sample) { return reason(impl_->online->add(sample)); }
std::optional<std::string> NavigatorBridge::add(LidarScan scan) { return reason(impl_->online->add(std::move(scan))); }
std::optional<std::string> NavigatorBridge::add(CameraFrame frame) {
  return reason(impl_->online->add(std::move(frame)));
}
void NavigatorBridge::add_start_reference(double time, const Eigen::Vector3d& position,
                                          const Eigen::Quaterniond& orientation) {
  NavState s;
  s.time = time;
  s.T_world_body = SE3(SO3(orientation), position);
  impl_->online->add_start_reference(s);
}

void NavigatorBridge::flush() { impl_->online->flush(); }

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
    out[k] = report_of(kNodeSensors[k], nav ? nav->health(kNodeSensors[k]) : h);
  }
  return out;
}

}  // namespace fednav::ros_node
