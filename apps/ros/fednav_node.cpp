// fednav_node: the federated navigator as a ROS 1 node (docs/ros.md). Subscribes to the IMU, a
// PointCloud2 and an Image (or CompressedImage) topic; publishes nav_msgs/Odometry with covariance
// after every IMU sample, the odom → base_link transform, a nav_msgs/Path and each sensor's health
// on /diagnostics. Two threads: ROS callbacks check and convert each message and queue it at once
// (so that the sockets drain and the streams keep their arrival order while a step runs); the
// worker takes the queue in order through the navigator and publishes.
#include "message_checks.hpp"
#include "navigator_bridge.hpp"

#include <fednav/core/error.hpp>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <fednav/FusionReset.h>
#include <fednav/LocalSolution.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#include <cstdio>
#include <deque>
#include <fstream>
#include <limits>
#include <vector>

namespace fednav::ros_node {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// The node's ROS parameters (docs/ros.md, "Parameters").
struct NodeSettings {
  BridgeSettings navigator;
  MessageChecks checks;
  std::string start_topic;  ///< nav_msgs/Odometry whose pose at the start instant is the start (empty: start_x...)
  std::string imu_topic = "/imu/data", lidar_topic = "/velodyne_points", camera_topic = "/camera/image_raw";
  bool camera_compressed = false;
  std::string odom_frame = "odom", base_frame = "base_link";
  bool publish_tf = true;
  double path_rate = 10.0;  ///< Hz of the poses kept in the Path
  /// wall s without any message after which everything buffered is processed (the end of a replay);
  /// data older than what a flush processed is refused, so this outlasts a busy player's stalls.
  double idle_flush = 3.0;
  double silence_warning = 2.0;  ///< wall s without a message on a used topic before it is reported
  std::string stats_file;        ///< where to write the counters and latencies at shutdown (JSON)
  int worker_nice = 0;           ///< the worker thread's nice above the node's (receiving first)
  /// The federation's topics (role main, lidar, camera): sub-filters' solutions, the main filter's resets.
  std::string solution_topic = "/fednav/local_solutions", reset_topic = "/fednav/fusion_resets";
};

NodeSettings read_settings(const ros::NodeHandle& p) {
  NodeSettings s;
  p.param<std::string>("config", s.navigator.config_file, "");
  p.param<std::string>("sensors", s.navigator.sensors_file, "");
  p.param<std::string>("method", s.navigator.method, "federated");
  p.param("use_lidar", s.navigator.use_lidar, true);
  p.param("use_camera", s.navigator.use_camera, true);
  // Three scalars: roscpp reads a list given on the command line (_start_position:=[...]) as text.
  p.param("start_x", s.navigator.start_position.x(), 0.0);
  p.param("start_y", s.navigator.start_position.y(), 0.0);
  p.param("start_z", s.navigator.start_position.z(), 0.0);
  double yaw_deg = 0.0;
  p.param("start_yaw_deg", yaw_deg, 0.0);
  s.navigator.start_yaw = yaw_deg * kPi / 180.0;
  p.param("tie_window", s.navigator.tie_window, 0.005);
  double max_latency = 0.06;
  p.param("max_latency", max_latency, max_latency);
  s.navigator.max_latency = max_latency;
  p.param("sensors_in_order", s.navigator.sensors_in_order, true);
  p.param<std::string>("start_topic", s.start_topic, "");
  p.param<std::string>("imu_topic", s.imu_topic, s.imu_topic);
  p.param<std::string>("lidar_topic", s.lidar_topic, s.lidar_topic);
  p.param<std::string>("camera_topic", s.camera_topic, s.camera_topic);
  p.param("camera_compressed", s.camera_compressed, false);
  p.param<std::string>("imu_frame", s.checks.imu_frame, "");
  p.param<std::string>("lidar_frame", s.checks.lidar_frame, "");
  p.param<std::string>("camera_frame", s.checks.camera_frame, "");
  p.param("max_future", s.checks.max_future, s.checks.max_future);
  p.param("max_age", s.checks.max_age, s.checks.max_age);
  p.param<std::string>("odom_frame", s.odom_frame, s.odom_frame);
  p.param<std::string>("base_frame", s.base_frame, s.base_frame);
  p.param("path_rate", s.path_rate, s.path_rate);
  p.param("idle_flush", s.idle_flush, s.idle_flush);
  p.param("silence_warning", s.silence_warning, s.silence_warning);
  p.param<std::string>("stats_file", s.stats_file, "");
  p.param("worker_nice", s.worker_nice, s.worker_nice);
  p.param<std::string>("role", s.navigator.role, "whole");
  p.param<std::string>("solution_topic", s.solution_topic, s.solution_topic);
  p.param<std::string>("reset_topic", s.reset_topic, s.reset_topic);
  // only the main filter's pose is the robot's (a sub-filter's is its own INS, kept near the fused
  // one by the resets)
  p.param("publish_tf", s.publish_tf, s.navigator.role == "whole" || s.navigator.role == "main");
  return s;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1;
  return v[std::min(k, v.size() - 1)];
}

// What the callbacks hand to the worker.
struct StartReference {
  double time = 0.0;
  Eigen::Vector3d position;
  Eigen::Quaterniond orientation;
};
struct Flush {};   // the topics are idle: process what the latency window holds
struct Report {};  // publish /diagnostics and the path
using Work =
    std::variant<ImuSample, LidarScan, CameraFrame, StartReference, Flush, Report, LocalSolutionData, FusionResetData>;

NavigationStateData data_of(const fednav::NavigationState& m) {
  NavigationStateData d;
  d.time = m.time;
  std::copy(m.position.begin(), m.position.end(), d.position.begin());
  std::copy(m.velocity.begin(), m.velocity.end(), d.velocity.begin());
  std::copy(m.orientation.begin(), m.orientation.end(), d.orientation.begin());
  std::copy(m.accel_bias.begin(), m.accel_bias.end(), d.accel_bias.begin());
  std::copy(m.gyro_bias.begin(), m.gyro_bias.end(), d.gyro_bias.begin());
  return d;
}

fednav::NavigationState message_of(const NavigationStateData& d) {
  fednav::NavigationState m;
  m.time = d.time;
  std::copy(d.position.begin(), d.position.end(), m.position.begin());
  std::copy(d.velocity.begin(), d.velocity.end(), m.velocity.begin());
  std::copy(d.orientation.begin(), d.orientation.end(), m.orientation.begin());
  std::copy(d.accel_bias.begin(), d.accel_bias.end(), m.accel_bias.begin());
  std::copy(d.gyro_bias.begin(), d.gyro_bias.end(), m.gyro_bias.begin());
  return m;
}

LocalSolutionData data_of(const fednav::LocalSolution& m) {
  LocalSolutionData d;
  d.sub_filter = m.sub_filter;
  d.time = m.time;
  d.state = data_of(m.state), d.prior_state = data_of(m.prior_state);
  d.covariance = m.covariance, d.prior_covariance = m.prior_covariance;
  d.innovation_ratio = m.innovation_ratio, d.innovation_scale = m.innovation_scale;
  d.health = m.health;
  d.last_reset = m.last_reset;
  return d;
}

fednav::LocalSolution message_of(const LocalSolutionData& d) {
  fednav::LocalSolution m;
  m.sub_filter = static_cast<std::uint8_t>(d.sub_filter);
  m.time = d.time;
  m.state = message_of(d.state), m.prior_state = message_of(d.prior_state);
  m.covariance = d.covariance, m.prior_covariance = d.prior_covariance;
  m.innovation_ratio = d.innovation_ratio, m.innovation_scale = d.innovation_scale;
  m.health = static_cast<std::uint8_t>(d.health);
  m.last_reset = d.last_reset;
  return m;
}

FusionResetData data_of(const fednav::FusionReset& m) {
  FusionResetData d;
  d.sequence = m.sequence;
  d.time = m.time;
  d.state = data_of(m.state);
  d.covariance = m.covariance;
  std::copy(m.beta.begin(), m.beta.end(), d.beta.begin());
  std::copy(m.health.begin(), m.health.end(), d.health.begin());
  d.reset = m.reset;
  return d;
}

fednav::FusionReset message_of(const FusionResetData& d) {
  fednav::FusionReset m;
  m.sequence = d.sequence;
  m.time = d.time;
  m.state = message_of(d.state);
  m.covariance = d.covariance;
  std::copy(d.beta.begin(), d.beta.end(), m.beta.begin());
  for (std::size_t k = 0; k < d.health.size(); ++k) m.health[k] = static_cast<std::uint8_t>(d.health[k]);
  m.reset = d.reset;
  return m;
}

// What the main filter saw of one sub-filter's solutions (its stats_file).
struct SolutionLog {
  std::size_t count = 0;
  std::optional<double> last;  // data s
  double largest_gap = 0.0;    // data s between consecutive solutions
};

class FednavNode {
 public:
  FednavNode(ros::NodeHandle& nh, const NodeSettings& s);
  ~FednavNode();
  FednavNode(const FednavNode&) = delete;
  FednavNode& operator=(const FednavNode&) = delete;
  /// Stops the worker once it has taken everything queued, and writes the counters.
  void finish();

 private:
  template <typename Measurement>
  void offer(int sensor, const std::string& topic, Checked<Measurement> checked);
  /// `stamp`: the data time of a measurement (else -inf).
  void queue(Work work, double stamp = -std::numeric_limits<double>::infinity());
  void work();
  void stop_worker();
  void handle(Work& work, double arrival);
  template <typename Measurement>
  void take(int sensor, Measurement m, double arrival);
  void note_if_live(double output_time);
  void drop(const std::string& topic, const Rejection& why);
  /// Drops so far on `topic` (all topics: "").
  std::size_t dropped(const std::string& topic) const;
  void write_stats() const;
  void on_imu(const sensor_msgs::Imu::ConstPtr& msg);
  void on_start_pose(const nav_msgs::Odometry::ConstPtr& msg);
  void on_cloud(const sensor_msgs::PointCloud2::ConstPtr& msg);
  void on_image(const sensor_msgs::Image::ConstPtr& msg);
  void on_compressed(const sensor_msgs::CompressedImage::ConstPtr& msg);
  void on_solution(const fednav::LocalSolution::ConstPtr& msg);
  void on_reset(const fednav::FusionReset::ConstPtr& msg);
  void advertise_federation(ros::NodeHandle& nh);
  bool header_ok(int sensor, const std::string& topic, const std_msgs::Header& h, const std::string& frame);
  void on_output(const PoseReport& r);
  void publish_odometry(const PoseReport& r);
  void on_timer(const ros::WallTimerEvent&);
  void publish_diagnostics();

  NodeSettings s_;
  NavigatorBridge bridge_;
  DropLog drops_;
  ros::Publisher odom_pub_, path_pub_, diag_pub_, federation_pub_;
  std::array<SolutionLog, 2> solutions_;  // role main: by sub-filter (0 LiDAR, 1 VO)
  tf2_ros::TransformBroadcaster tf_;
  std::vector<ros::Subscriber> subs_;
  ros::Subscriber start_sub_;
  ros::WallTimer timer_;
  nav_msgs::Path path_;
  std::array<std::string, 3> topics_;
  std::array<bool, 3> used_{true, false, false};
  std::array<std::atomic<std::size_t>, 3> received_{};
  std::array<double, 3> last_wall_{};  // wall s of each topic's latest message
  double last_any_wall_ = 0.0;
  ros::Time newest_stamp_;  // of the messages taken
  bool flushed_ = false;
  double last_diagnostics_ = 0.0;  // wall s
  std::size_t published_ = 0;
  // LiDAR message → the first pose corrected by it: (stamp, wall s of arrival).
  std::deque<std::pair<double, double>> pending_scans_;
  std::vector<double> latencies_;
  std::vector<double> queue_waits_;  // wall s each IMU sample waited for the worker, once live
  mutable std::mutex drops_mutex_;
  // The queue from the callbacks to the worker: (work, wall s of arrival).
  std::mutex inbox_mutex_;
  std::condition_variable inbox_ready_;
  std::deque<std::pair<Work, double>> inbox_;
  double newest_arrival_ = -std::numeric_limits<double>::infinity();  // data s of the newest measurement queued
  bool stop_ = false;
  bool caught_up_ = false;         // worker: live since the start's backlog was worked off
  double running_since_ = 0.0;     // wall s the start was reached
  double catch_up_seconds_ = 0.0;  // wall s from the start to the backlog done
  std::thread worker_;
};

FednavNode::FednavNode(ros::NodeHandle& nh, const NodeSettings& s) : s_(s), bridge_(s.navigator) {
  ros::NodeHandle pn("~");
  // the start's backlog comes out in one burst (seconds of IMU samples, a main filter's fast)
  odom_pub_ = pn.advertise<nav_msgs::Odometry>("odom", 2000);
  path_pub_ = pn.advertise<nav_msgs::Path>("path", 2);
  diag_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  path_.header.frame_id = s.odom_frame;
  topics_ = {s.imu_topic, s.lidar_topic, s.camera_topic};
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  // Queues long enough for a few seconds of each sensor: a slow step delays, it does not drop.
  subs_.push_back(nh.subscribe(s.imu_topic, 2000, &FednavNode::on_imu, this, hints));
  // a member of the federation subscribes to its own sensor only
  const std::string& role = s.navigator.role;
  used_[1] = s.navigator.use_lidar && bridge_.sensors().lidar.has_value() && (role == "whole" || role == "lidar");
  used_[2] = s.navigator.use_camera && bridge_.sensors().camera.has_value() && (role == "whole" || role == "camera");
  if (used_[1]) subs_.push_back(nh.subscribe(s.lidar_topic, 50, &FednavNode::on_cloud, this, hints));
  if (used_[2] && s.camera_compressed)
    subs_.push_back(nh.subscribe(s.camera_topic, 150, &FednavNode::on_compressed, this, hints));
  else if (used_[2])
    subs_.push_back(nh.subscribe(s.camera_topic, 150, &FednavNode::on_image, this, hints));
  if (!s.start_topic.empty()) start_sub_ = nh.subscribe(s.start_topic, 2000, &FednavNode::on_start_pose, this, hints);
  advertise_federation(nh);
  bridge_.set_output([this](const PoseReport& r) { on_output(r); });
  bridge_.set_refusal([this](int sensor, const std::string& why) {
    drop(topics_[static_cast<std::size_t>(sensor)], {"refused by the navigator", why});
  });
  last_any_wall_ = ros::WallTime::now().toSec();
  last_wall_.fill(last_any_wall_);
  ROS_INFO("fednav_node: IMU %s, LiDAR %s, camera %s%s; %s", s.imu_topic.c_str(),
           used_[1] ? s.lidar_topic.c_str() : "(unused)", used_[2] ? s.camera_topic.c_str() : "(unused)",
           s.camera_compressed ? " (compressed)" : "", bridge_.status().c_str());
  worker_ = std::thread([this] { work(); });  // from here on only the worker touches bridge_
  timer_ = nh.createWallTimer(ros::WallDuration(0.25), &FednavNode::on_timer, this);
}

// The main filter takes solutions and sends resets, latched: a sub-filter node (re)started later
// gets the latest at once. A sub-filter does the opposite.
void FednavNode::advertise_federation(ros::NodeHandle& nh) {
  const std::string& role = s_.navigator.role;
  if (role == "whole") return;
  const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
  if (role == "main") {
    federation_pub_ = nh.advertise<fednav::FusionReset>(s_.reset_topic, 100, true);
    subs_.push_back(nh.subscribe(s_.solution_topic, 100, &FednavNode::on_solution, this, hints));
  } else {
    federation_pub_ = nh.advertise<fednav::LocalSolution>(s_.solution_topic, 100);
    subs_.push_back(nh.subscribe(s_.reset_topic, 200, &FednavNode::on_reset, this, hints));
  }
  bridge_.set_federation_output([this](const LocalSolutionData& d) { federation_pub_.publish(message_of(d)); },
                                [this](const FusionResetData& d) { federation_pub_.publish(message_of(d)); });
}

void FednavNode::on_solution(const fednav::LocalSolution::ConstPtr& msg) { queue(data_of(*msg)); }

void FednavNode::on_reset(const fednav::FusionReset::ConstPtr& msg) { queue(data_of(*msg)); }

FednavNode::~FednavNode() {
  if (worker_.joinable()) stop_worker();
}

bool FednavNode::header_ok(int sensor, const std::string& topic, const std_msgs::Header& h, const std::string& frame) {
  const double wall = ros::WallTime::now().toSec();
  ++received_[static_cast<std::size_t>(sensor)];
  last_wall_[static_cast<std::size_t>(sensor)] = last_any_wall_ = wall;
  // The clock: ROS time, or the newest stamp taken when that is ahead (a replay's /clock arrives on
  // a topic of its own and lags the sensors when the machine is busy).
  const ros::Time clock = std::max(ros::Time::now(), newest_stamp_);
  if (const auto why = check_header(h, clock, frame, s_.checks)) {
    drop(topic, *why);
    return false;
  }
  newest_stamp_ = std::max(newest_stamp_, h.stamp);
  return true;
}

void FednavNode::drop(const std::string& topic, const Rejection& why) {
  const std::lock_guard<std::mutex> lock(drops_mutex_);
  drops_.drop(topic, why);
}

std::size_t FednavNode::dropped(const std::string& topic) const {
  const std::lock_guard<std::mutex> lock(drops_mutex_);
  return topic.empty() ? drops_.total() : drops_.count(topic);
}

template <typename Measurement>
void FednavNode::offer(int, const std::string& topic, Checked<Measurement> checked) {
  if (auto* why = std::get_if<Rejection>(&checked)) return drop(topic, *why);
  flushed_ = false;
  Measurement& m = std::get<Measurement>(checked);
  const double time = m.time;
  queue(std::move(m), time);
}

void FednavNode::queue(Work work, double stamp) {
  const double arrival = ros::WallTime::now().toSec();
  {
    const std::lock_guard<std::mutex> lock(inbox_mutex_);
    newest_arrival_ = std::max(newest_arrival_, stamp);
    inbox_.emplace_back(std::move(work), arrival);
  }
  inbox_ready_.notify_one();
}

void FednavNode::work() {
  // Below the receiving threads: when the machine is busy, a step waits, the sockets do not (a
  // cloud read late would arrive after IMU samples beyond the navigator's max_latency).
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  if (setpriority(PRIO_PROCESS, tid, getpriority(PRIO_PROCESS, tid) + s_.worker_nice) != 0)
    ROS_WARN("fednav_node: could not lower the worker thread's priority");
  std::unique_lock<std::mutex> lock(inbox_mutex_);
  for (;;) {
    inbox_ready_.wait(lock, [this] { return stop_ || !inbox_.empty(); });
    if (inbox_.empty()) return;  // stopped, everything taken
    std::pair<Work, double> next = std::move(inbox_.front());
    inbox_.pop_front();
    lock.unlock();
    handle(next.first, next.second);
    lock.lock();
  }
}

template <typename Measurement>
void FednavNode::take(int sensor, Measurement m, double arrival) {
  if (sensor == 1 && caught_up_) pending_scans_.emplace_back(m.time, arrival);
  if (sensor == 0 && caught_up_) queue_waits_.push_back(ros::WallTime::now().toSec() - arrival);
  const bool was_running = bridge_.running();
  if (const auto why = bridge_.add(std::move(m)))
    drop(topics_[static_cast<std::size_t>(sensor)], {"refused by the navigator", *why});
  if (!was_running && bridge_.running()) running_since_ = ros::WallTime::now().toSec();
}

void FednavNode::handle(Work& w, double arrival) {
  if (auto* imu = std::get_if<ImuSample>(&w)) return take(0, *imu, arrival);
  if (auto* scan = std::get_if<LidarScan>(&w)) return take(1, std::move(*scan), arrival);
  if (auto* frame = std::get_if<CameraFrame>(&w)) return take(2, std::move(*frame), arrival);
  if (auto* ref = std::get_if<StartReference>(&w)) {
    if (!bridge_.running()) bridge_.add_start_reference(ref->time, ref->position, ref->orientation);
    return;
  }
  if (auto* solution = std::get_if<LocalSolutionData>(&w)) {
    if (const auto why = bridge_.add(*solution)) return drop(s_.solution_topic, {"refused by the main filter", *why});
    if (solution->sub_filter < 0 || solution->sub_filter > 1) return;
    SolutionLog& log = solutions_[static_cast<std::size_t>(solution->sub_filter)];
    if (log.last) log.largest_gap = std::max(log.largest_gap, solution->time - *log.last);
    log.last = solution->time;
    ++log.count;
    return;
  }
  if (auto* reset = std::get_if<FusionResetData>(&w)) {
    const bool was_running = bridge_.running();
    // before the start, resets the IMU held does not cover yet are expected: not logged
    if (const auto why = bridge_.add(*reset); why && was_running)
      drop(s_.reset_topic, {"refused by the sub-filter", *why});
    if (!was_running && bridge_.running()) running_since_ = ros::WallTime::now().toSec();
    return;
  }
  if (std::holds_alternative<Flush>(w)) {
    pending_scans_.clear();  // their poses come from the flush, not from live processing
    bridge_.flush();
    if (received_[0] > 0) write_stats();
    return;
  }
  publish_diagnostics();
  if (!path_.poses.empty()) {
    path_.header.stamp = path_.poses.back().header.stamp;
    path_pub_.publish(path_);
  }
}

void FednavNode::stop_worker() {
  {
    const std::lock_guard<std::mutex> lock(inbox_mutex_);
    stop_ = true;
  }
  inbox_ready_.notify_one();
  worker_.join();
}

void FednavNode::finish() {
  timer_.stop();
  stop_worker();
  write_stats();
}

void FednavNode::on_imu(const sensor_msgs::Imu::ConstPtr& msg) {
  if (header_ok(0, s_.imu_topic, msg->header, s_.checks.imu_frame)) offer(0, s_.imu_topic, to_imu(*msg));
}

// The reference the start is taken from, until the navigator runs (as the bag reader reads it).
void FednavNode::on_start_pose(const nav_msgs::Odometry::ConstPtr& msg) {
  const auto& q = msg->pose.pose.orientation;
  const auto& p = msg->pose.pose.position;
  const Eigen::Quaterniond e(q.w, q.x, q.y, q.z);
  if (!(e.norm() > 1e-6) || !std::isfinite(e.norm()) || !std::isfinite(p.x + p.y + p.z))
    return drop(s_.start_topic, {"non-finite field", "pose without a valid orientation or position"});
  queue(StartReference{seconds_of(msg->header.stamp), {p.x, p.y, p.z}, e.normalized()});
}

void FednavNode::on_cloud(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  if (header_ok(1, s_.lidar_topic, msg->header, s_.checks.lidar_frame))
    offer(1, s_.lidar_topic, to_scan(*msg, s_.lidar_topic));
}

void FednavNode::on_image(const sensor_msgs::Image::ConstPtr& msg) {
  if (header_ok(2, s_.camera_topic, msg->header, s_.checks.camera_frame))
    offer(2, s_.camera_topic, to_frame(*msg, s_.camera_topic));
}

void FednavNode::on_compressed(const sensor_msgs::CompressedImage::ConstPtr& msg) {
  if (header_ok(2, s_.camera_topic, msg->header, s_.checks.camera_frame))
    offer(2, s_.camera_topic, to_frame(*msg, s_.camera_topic));
}

// The start's backlog (every scan and image buffered before the alignment, fed as `fednav run`
// feeds them) is worked off inside the navigator step by step while live messages queue behind
// it. The worker is live once its output is as recent as the navigator's latency window allows
// behind the newest message received; latencies and waits are measured from then on.
void FednavNode::note_if_live(double output_time) {
  if (caught_up_) return;
  constexpr double kMargin = 0.05;  // s of data: the tie window, a step, the IMU period
  double newest = 0.0;
  {
    const std::lock_guard<std::mutex> lock(inbox_mutex_);
    newest = newest_arrival_;
  }
  if (newest - output_time > *s_.navigator.max_latency + kMargin) return;
  caught_up_ = true;
  catch_up_seconds_ = ros::WallTime::now().toSec() - running_since_;
}

void FednavNode::on_output(const PoseReport& r) {
  publish_odometry(r);
  note_if_live(r.time);
  // The LiDAR latency: the first pose after the scan was taken is the one it corrected.
  const auto& lidar = r.sensors[1].last_time;
  if (lidar && !pending_scans_.empty()) {
    const double now = ros::WallTime::now().toSec();
    while (!pending_scans_.empty() && pending_scans_.front().first <= *lidar) {
      latencies_.push_back(now - pending_scans_.front().second);
      pending_scans_.pop_front();
    }
  }
  if (path_.poses.empty() || r.time - path_.poses.back().header.stamp.toSec() >= 1.0 / s_.path_rate - 1e-9) {
    geometry_msgs::PoseStamped p;
    p.header.stamp.fromNSec(static_cast<std::uint64_t>(std::llround(r.time * 1e9)));
    p.header.frame_id = s_.odom_frame;
    p.pose.position.x = r.position.x(), p.pose.position.y = r.position.y(), p.pose.position.z = r.position.z();
    p.pose.orientation.w = r.orientation.w(), p.pose.orientation.x = r.orientation.x();
    p.pose.orientation.y = r.orientation.y(), p.pose.orientation.z = r.orientation.z();
    path_.poses.push_back(p);
  }
}

void FednavNode::publish_odometry(const PoseReport& r) {
  nav_msgs::Odometry o;
  o.header.stamp.fromNSec(static_cast<std::uint64_t>(std::llround(r.time * 1e9)));
  o.header.frame_id = s_.odom_frame;
  o.child_frame_id = s_.base_frame;
  o.pose.pose.position.x = r.position.x(), o.pose.pose.position.y = r.position.y();
  o.pose.pose.position.z = r.position.z();
  o.pose.pose.orientation.w = r.orientation.w(), o.pose.pose.orientation.x = r.orientation.x();
  o.pose.pose.orientation.y = r.orientation.y(), o.pose.pose.orientation.z = r.orientation.z();
  o.twist.twist.linear.x = r.velocity_body.x(), o.twist.twist.linear.y = r.velocity_body.y();
  o.twist.twist.linear.z = r.velocity_body.z();
  o.twist.twist.angular.x = r.angular_velocity_body.x(), o.twist.twist.angular.y = r.angular_velocity_body.y();
  o.twist.twist.angular.z = r.angular_velocity_body.z();
  std::copy(r.pose_covariance.begin(), r.pose_covariance.end(), o.pose.covariance.begin());
  std::copy(r.twist_covariance.begin(), r.twist_covariance.end(), o.twist.covariance.begin());
  odom_pub_.publish(o);
  ++published_;
  if (!s_.publish_tf) return;
  geometry_msgs::TransformStamped t;
  t.header = o.header;
  t.child_frame_id = s_.base_frame;
  t.transform.translation.x = r.position.x(), t.transform.translation.y = r.position.y();
  t.transform.translation.z = r.position.z();
  t.transform.rotation = o.pose.pose.orientation;
  tf_.sendTransform(t);
}

void FednavNode::on_timer(const ros::WallTimerEvent&) {
  const double now = ros::WallTime::now().toSec();
  // The end of a replay, or every sensor stopped: process what the latency window still holds.
  if (!flushed_ && now - last_any_wall_ > s_.idle_flush) {
    queue(Flush{});
    flushed_ = true;
  }
  for (std::size_t k = 0; k < 3; ++k) {
    if (!used_[k] || now - last_wall_[k] < s_.silence_warning) continue;
    ROS_WARN_THROTTLE(10.0, "fednav_node: %s: %s for %.1f s", topics_[k].c_str(),
                      received_[k] == 0 ? "nothing received" : "no message", now - last_wall_[k]);
  }
  if (now - last_diagnostics_ < 1.0) return;
  last_diagnostics_ = now;
  queue(Report{});
}

void FednavNode::publish_diagnostics() {
  diagnostic_msgs::DiagnosticArray a;
  a.header.stamp = ros::Time::now();
  auto kv = [](const std::string& key, const std::string& value) {
    diagnostic_msgs::KeyValue k;
    k.key = key, k.value = value;
    return k;
  };
  diagnostic_msgs::DiagnosticStatus nav;
  nav.name = "fednav: navigator";
  nav.hardware_id = "fednav";
  nav.level = bridge_.running() ? diagnostic_msgs::DiagnosticStatus::OK : diagnostic_msgs::DiagnosticStatus::WARN;
  nav.message = bridge_.status();
  nav.values.push_back(kv("odometry messages", std::to_string(published_)));
  nav.values.push_back(kv("messages dropped", std::to_string(dropped(""))));
  nav.values.push_back(kv("lidar latency p99 [ms]", std::to_string(1e3 * percentile(latencies_, 0.99))));
  a.status.push_back(nav);
  const std::array<SensorReport, 3> health = bridge_.health();
  for (std::size_t k = 0; k < 3; ++k) {
    diagnostic_msgs::DiagnosticStatus st;
    st.name = "fednav: " + health[k].name;
    st.hardware_id = topics_[k];
    st.level = static_cast<std::uint8_t>(used_[k] ? health[k].level : 0);
    st.message = used_[k] ? health[k].state + (health[k].message.empty() ? "" : ": " + health[k].message) : "unused";
    st.values.push_back(kv("topic", topics_[k]));
    st.values.push_back(kv("received", std::to_string(received_[k])));
    st.values.push_back(kv("dropped", std::to_string(dropped(topics_[k]))));
    st.values.push_back(kv("taken by the navigator", std::to_string(health[k].received)));
    a.status.push_back(st);
  }
  diag_pub_.publish(a);
}

void FednavNode::write_stats() const {
  const char* names[3] = {"imu", "lidar", "camera"};
  std::string json = "{\n  \"received\": {";
  for (std::size_t k = 0; k < 3; ++k)
    json += std::string(k ? ", " : "") + "\"" + names[k] + "\": " + std::to_string(received_[k]);
  json += "},\n  \"dropped\": {";
  for (std::size_t k = 0; k < 3; ++k)
    json += std::string(k ? ", " : "") + "\"" + names[k] + "\": " + std::to_string(dropped(topics_[k]));
  json += "},\n  \"odometry_published\": " + std::to_string(published_);
  json += ",\n  \"start_catch_up_s\": " + (caught_up_ ? std::to_string(catch_up_seconds_) : std::string("null"));
  json += ",\n  \"imu_queue_wait_ms\": {\"p50\": " + std::to_string(1e3 * percentile(queue_waits_, 0.5)) +
          ", \"p99\": " + std::to_string(1e3 * percentile(queue_waits_, 0.99)) +
          ", \"max\": " + std::to_string(1e3 * percentile(queue_waits_, 1.0)) + "}";
  json += ",\n  \"lidar_latency_ms\": {\"count\": " + std::to_string(latencies_.size()) +
          ", \"p50\": " + std::to_string(1e3 * percentile(latencies_, 0.5)) +
          ", \"p99\": " + std::to_string(1e3 * percentile(latencies_, 0.99)) +
          ", \"max\": " + std::to_string(1e3 * percentile(latencies_, 1.0)) + "}";
  if (s_.navigator.role == "main") {
    const std::array<SensorReport, 3> health = bridge_.health();
    json += ",\n  \"sub_filters\": {";
    for (std::size_t k = 0; k < 2; ++k) {
      const SolutionLog& log = solutions_[k];
      json += std::string(k ? ", " : "") + "\"" + names[k + 1] + "\": {\"solutions\": " + std::to_string(log.count) +
              ", \"largest_gap_s\": " + std::to_string(log.largest_gap) +
              ", \"last_s\": " + (log.last ? std::to_string(*log.last) : std::string("null")) + ", \"state\": \"" +
              health[k + 1].state + "\"}";
    }
    json += "}";
  }
  json += "\n}\n";
  ROS_INFO_STREAM("fednav_node: " << json);
  if (s_.stats_file.empty()) return;
  // Written whole, then renamed: a reader never sees half a file.
  const std::string part = s_.stats_file + ".part";
  std::ofstream(part) << json;
  std::rename(part.c_str(), s_.stats_file.c_str());
}

}  // namespace
}  // namespace fednav::ros_node

int main(int argc, char** argv) {
  ros::init(argc, argv, "fednav_node");
  ros::NodeHandle nh;
  try {
    fednav::ros_node::NodeSettings settings = fednav::ros_node::read_settings(ros::NodeHandle("~"));
    // --config FILE / --sensors FILE on the command line take precedence over the parameters.
    for (int i = 1; i + 1 < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--config")
        settings.navigator.config_file = argv[++i];
      else if (arg == "--sensors")
        settings.navigator.sensors_file = argv[++i];
    }
    fednav::ros_node::FednavNode node(nh, settings);
    ros::spin();
    node.finish();
  } catch (const fednav::Error& e) {
    ROS_FATAL("fednav_node: %s", e.what());
    return 1;
  }
  return 0;
}
