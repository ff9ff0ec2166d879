// A ROS 1 bag as a dataset (docs/io.md, "ROS 1 bags"): topics chosen by message type (or named in
// DatasetOptions::topics), one pass over the chosen topics at open that keeps the small messages
// (IMU, odometry, fixes, ground truth, /tf_static) and only the header stamp and position of each
// scan and image, and extrinsics from /tf_static, a sensors.yaml beside the bag, or identity.
#if FEDNAV_HAVE_ROSBAG

#include <fednav/core/error.hpp>
#include <fednav/io/sensors_yaml.hpp>

#include "io/dataset_readers.hpp"
#include "io/rosbag_reader.hpp"
#include "io/rosbag_series.hpp"
#include "io/rosbag_source.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <std_msgs/Header.h>
#include <tf2_msgs/TFMessage.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <queue>
#include <set>

namespace fs = std::filesystem;

namespace fednav::io::detail {
namespace {

const std::string kImu = "sensor_msgs/Imu";
const std::string kCloud = "sensor_msgs/PointCloud2";
const std::string kImage = "sensor_msgs/Image";
const std::string kCompressed = "sensor_msgs/CompressedImage";
const std::string kCameraInfo = "sensor_msgs/CameraInfo";
const std::string kOdometry = "nav_msgs/Odometry";
const std::string kPose = "geometry_msgs/PoseStamped";
const std::string kTransform = "geometry_msgs/TransformStamped";
const std::string kFix = "sensor_msgs/NavSatFix";
const std::string kTf = "tf2_msgs/TFMessage";
// The IMU rate is the median interval of the first messages: enough for a median, and a long bag's
// stamps are not held.
constexpr std::size_t kRateMessages = 100000;

using TopicTypes = std::map<std::string, std::string>;  // topic → message type, in name order

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& item : items) s += (s.empty() ? "" : ", ") + item;
  return s;
}

bool is_groundtruth_name(const std::string& topic) {
  return topic.find("ground_truth") != std::string::npos || topic.find("groundtruth") != std::string::npos;
}

// The topic for one role: the one the caller named (which must exist with an accepted type), or the
// first in name order of an accepted type that `eligible` admits.
std::string choose_topic(const TopicTypes& types, const std::string& requested,
                         const std::vector<std::string>& accepted,
                         const std::function<bool(const std::string&, const std::string&)>& eligible,
                         const std::string& role, const std::string& path, std::vector<std::string>& notes) {
  const auto accepts = [&](const std::string& type) {
    return std::find(accepted.begin(), accepted.end(), type) != accepted.end();
  };
  if (!requested.empty()) {
    const auto it = types.find(requested);
    if (it == types.end()) {
      throw FileError(path, "topic " + requested + " (DatasetOptions::topics." + role + ") is not in the bag");
    }
    if (!accepts(it->second)) {
      throw FileError(path, "topic " + requested + " (DatasetOptions::topics." + role + ") is a " + it->second +
                                ", not a " + join(accepted));
    }
    return requested;
  }
  std::vector<std::string> candidates;
  for (const auto& [topic, type] : types) {
    if (accepts(type) && eligible(topic, type)) candidates.push_back(topic);
  }
  if (candidates.empty()) return {};
  if (candidates.size() > 1) {
    notes.push_back(role + ": topics " + join(candidates) + "; " + candidates.front() +
                    " used (the first by name; DatasetOptions::topics." + role + " chooses another)");
  }
  return candidates.front();
}

struct ChosenTopics {
  std::string imu, lidar, camera, camera_info, odometry, groundtruth, gnss, tf_static;
};

ChosenTopics choose_topics(const TopicTypes& types, const RosbagTopics& wanted, const std::string& path,
                           std::vector<std::string>& notes) {
  const auto any = [](const std::string&, const std::string&) { return true; };
  ChosenTopics t;
  t.imu = choose_topic(types, wanted.imu, {kImu}, any, "imu", path, notes);
  t.lidar = choose_topic(types, wanted.lidar, {kCloud}, any, "lidar", path, notes);
  t.camera = choose_topic(types, wanted.camera, {kImage, kCompressed}, any, "camera", path, notes);
  t.camera_info = choose_topic(types, wanted.camera_info, {kCameraInfo}, any, "camera_info", path, notes);
  t.groundtruth = choose_topic(
      types, wanted.groundtruth, {kPose, kTransform, kOdometry},
      [](const std::string& topic, const std::string& type) { return type != kOdometry || is_groundtruth_name(topic); },
      "groundtruth", path, notes);
  t.odometry = choose_topic(
      types, wanted.odometry, {kOdometry},
      [&](const std::string& topic, const std::string&) {
        return topic != t.groundtruth && !is_groundtruth_name(topic);
      },
      "odometry", path, notes);
  t.gnss = choose_topic(types, wanted.gnss, {kFix}, any, "gnss", path, notes);
  const auto tf = types.find("/tf_static");
  if (tf != types.end() && tf->second == kTf) t.tf_static = tf->first;

  const std::set<std::string> used{t.imu,      t.lidar,       t.camera, t.camera_info,
                                   t.odometry, t.groundtruth, t.gnss,   t.tf_static};
  std::vector<std::string> unused;
  for (const auto& [topic, type] : types) {
    if (used.count(topic) == 0) unused.push_back(topic + " (" + type + ")");
  }
  if (!unused.empty()) notes.push_back("topics not used: " + join(unused));
  return t;
}

// The static transforms of /tf_static as a graph; T_a_b between any two connected frames.
class StaticFrames {
 public:
  void add(const geometry_msgs::TransformStamped& t, std::size_t& bad) {
    const SE3 T_parent_child(SO3(quaternion(t.transform.rotation, bad)), vec(t.transform.translation));
    edges_[frame_name(t.header.frame_id)].push_back({frame_name(t.child_frame_id), T_parent_child});
    edges_[frame_name(t.child_frame_id)].push_back({frame_name(t.header.frame_id), T_parent_child.inverse()});
  }
  [[nodiscard]] bool empty() const { return edges_.empty(); }
  /// T_from_to (takes points of frame `to` into frame `from`), by breadth-first search.
  [[nodiscard]] std::optional<SE3> find(const std::string& from, const std::string& to) const {
    if (from == to) return SE3();
    std::map<std::string, SE3> reached{{from, SE3()}};
    std::queue<std::string> open;
    open.push(from);
    while (!open.empty()) {
      const std::string frame = open.front();
      open.pop();
      const auto it = edges_.find(frame);
      if (it == edges_.end()) continue;
      for (const Edge& e : it->second) {
        if (reached.count(e.to) != 0) continue;
        reached[e.to] = reached[frame] * e.T_from_to;
        if (e.to == to) return reached[e.to];
        open.push(e.to);
      }
    }
    return std::nullopt;
  }

 private:
  struct Edge {
    std::string to;
    SE3 T_from_to;
  };
  std::map<std::string, std::vector<Edge>> edges_;
};

// The header of a message, without decoding the rest (std_msgs/Header is the first field of
// every stamped message).
std_msgs::Header read_header(const rosbag::MessageInstance& m) {
  std::vector<std::uint8_t> bytes(m.size());
  ros::serialization::OStream out(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  m.write(out);
  ros::serialization::IStream in(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  std_msgs::Header header;
  ros::serialization::deserialize(in, header);
  return header;
}

// Everything the pass over the bag collects besides DatasetContents.
struct PassState {
  TopicClock imu, lidar, camera, odometry, groundtruth, gnss;
  StaticFrames frames;
  BagSamples<ImuSample> imu_samples;
  BagSamples<ImuOrientation> orientations;
  BagSamples<OdometrySample> odometry_samples;
  BagSamples<NavState> groundtruth_states;
  BagSamples<GnssFix> fixes;
  std::vector<Time> imu_times;  ///< of the first kRateMessages IMU messages, for the rate
  std::optional<sensor_msgs::CameraInfo> camera_info;
  std::optional<sensor_msgs::PointCloud2> first_cloud;
  std::optional<CameraFrame> first_image;
  std::map<std::string, std::pair<ros::Time, std::uint32_t>> last_bag_time;  // per topic: time, rank
  std::size_t bad_quaternions = 0, fixes_without_fix = 0;
  std::string groundtruth_type;
  std::string odometry_child;  ///< child_frame_id of the first odometry message
  // sums of the per-axis variances of the Imu messages that give them (REP 145: [0] = −1 says none)
  double gyro_variance = 0.0, accel_variance = 0.0;
  std::size_t gyro_covariances = 0, accel_covariances = 0;
};

void add_imu_covariances(const sensor_msgs::Imu& msg, PassState& p) {
  const auto mean_diagonal = [](const auto& c) { return (c[0] + c[4] + c[8]) / 3.0; };
  if (msg.angular_velocity_covariance[0] > 0.0 && std::isfinite(mean_diagonal(msg.angular_velocity_covariance))) {
    p.gyro_variance += mean_diagonal(msg.angular_velocity_covariance);
    ++p.gyro_covariances;
  }
  if (msg.linear_acceleration_covariance[0] > 0.0 && std::isfinite(mean_diagonal(msg.linear_acceleration_covariance))) {
    p.accel_variance += mean_diagonal(msg.linear_acceleration_covariance);
    ++p.accel_covariances;
  }
}

BagMessageRef bag_ref(PassState& p, const rosbag::MessageInstance& m) {
  const auto it = p.last_bag_time.find(m.getTopic());
  if (it != p.last_bag_time.end() && it->second.first == m.getTime()) {
    ++it->second.second;
    return {m.getTime(), it->second.second};
  }
  p.last_bag_time[m.getTopic()] = {m.getTime(), 0};
  return {m.getTime(), 0};
}

// A scan or an image: only its header and its position in the bag, decoded when it is used. The
// first one is decoded now, so that a topic whose messages cannot be used is refused at open.
void read_scan_or_image(const rosbag::MessageInstance& m, bool lidar, const std::string& path, BagSource& source,
                        PassState& p, DatasetContents& c) {
  const BagMessageRef ref = bag_ref(p, m);
  const std_msgs::Header h = read_header(m);
  if (!(lidar ? p.lidar : p.camera).accept(h, path)) return;
  (lidar ? source.lidar : source.camera).push_back(ref);
  (lidar ? c.lidar : c.camera).push_back({to_seconds(h.stamp), path + ":" + m.getTopic()});
  const std::string where = "topic " + m.getTopic() + ", message 0";
  if (lidar && !p.first_cloud) {
    p.first_cloud = *instantiate<sensor_msgs::PointCloud2>(m, path);
    (void)decode_point_cloud(*p.first_cloud, path, where);  // refuses a cloud without x, y, z now
  } else if (!lidar && !p.first_image) {
    p.first_image = source.camera_compressed
                        ? decode_compressed_image(*instantiate<sensor_msgs::CompressedImage>(m, path), path, where)
                        : decode_image(*instantiate<sensor_msgs::Image>(m, path), path, where);
  }
}

void read_imu(const rosbag::MessageInstance& m, const std::string& path, PassState& p) {
  const auto msg = instantiate<sensor_msgs::Imu>(m, path);
  if (!p.imu.accept(msg->header, path)) return;
  const ImuSample sample = imu_sample(*msg);
  p.imu_samples.add(sample);
  if (p.imu_times.size() < kRateMessages) p.imu_times.push_back(sample.time);
  if (const auto orientation = imu_orientation(*msg)) p.orientations.add(*orientation);
  add_imu_covariances(*msg, p);
}

void read_odometry(const rosbag::MessageInstance& m, const std::string& path, PassState& p) {
  const auto msg = instantiate<nav_msgs::Odometry>(m, path);
  if (!p.odometry.accept(msg->header, path)) return;
  if (p.odometry_child.empty()) p.odometry_child = frame_name(msg->child_frame_id);
  p.odometry_samples.add(odometry_sample(*msg, p.bad_quaternions));
}

void read_groundtruth(const rosbag::MessageInstance& m, const std::string& path, PassState& p) {
  p.groundtruth_type = m.getDataType();
  if (const auto state = groundtruth_state(m, path, p.groundtruth, p.bad_quaternions)) p.groundtruth_states.add(*state);
}

void read_gnss(const rosbag::MessageInstance& m, const std::string& path, PassState& p) {
  const auto msg = instantiate<sensor_msgs::NavSatFix>(m, path);
  if (!p.gnss.accept(msg->header, path)) return;
  if (const auto fix = gnss_fix(*msg)) {
    p.fixes.add(*fix);
  } else {
    ++p.fixes_without_fix;
  }
}

// One message of a chosen topic, to the reader of its kind.
void read_message(const rosbag::MessageInstance& m, const ChosenTopics& t, const std::string& path, BagSource& source,
                  PassState& p, DatasetContents& c) {
  const std::string& topic = m.getTopic();
  if (topic == t.lidar || topic == t.camera) {
    read_scan_or_image(m, topic == t.lidar, path, source, p, c);
  } else if (topic == t.imu) {
    read_imu(m, path, p);
  } else if (topic == t.odometry) {
    read_odometry(m, path, p);
  } else if (topic == t.groundtruth) {
    read_groundtruth(m, path, p);
  } else if (topic == t.gnss) {
    read_gnss(m, path, p);
  } else if (topic == t.camera_info) {
    if (!p.camera_info) p.camera_info = *instantiate<sensor_msgs::CameraInfo>(m, path);
  } else if (topic == t.tf_static) {
    // the message is held for the loop: a range over a temporary's member would outlive it
    const auto message = instantiate<tf2_msgs::TFMessage>(m, path);
    for (const auto& tf : message->transforms) p.frames.add(tf, p.bad_quaternions);
  }
}

// One pass over the chosen topics in bag order. A bag damaged part-way (a chunk that cannot be
// read or decompressed) keeps what was read before the damage, with a note.
void read_messages(rosbag::Bag& bag, const ChosenTopics& t, const std::string& path, BagSource& source, PassState& p,
                   DatasetContents& c) {
  std::vector<std::string> topics;
  for (const std::string* topic :
       {&t.imu, &t.lidar, &t.camera, &t.camera_info, &t.odometry, &t.groundtruth, &t.gnss, &t.tf_static}) {
    if (!topic->empty()) topics.push_back(*topic);
  }
  if (topics.empty()) return;
  rosbag::View view(bag, rosbag::TopicQuery(topics));
  ros::Time reached;
  std::size_t read = 0;
  try {
    for (const rosbag::MessageInstance& m : view) {
      reached = m.getTime();
      read_message(m, t, path, source, p, c);
      ++read;
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    if (read == 0) throw FileError(path, std::string("cannot read the bag's messages: ") + e.what());
    c.notes.push_back(path + ": damaged after bag time " + bag_seconds(to_seconds(reached)) + " s (" + e.what() +
                      "): the " + std::to_string(read) + " messages before it are used, the rest is left out");
  }
}

std::optional<SensorsInfo> sensors_beside(const std::string& path, const std::string& chosen) {
  if (!chosen.empty()) return read_sensors_yaml(chosen);
  const fs::path bag(path);
  for (const fs::path& yaml : {fs::path(bag).replace_extension(".sensors.yaml"), bag.parent_path() / "sensors.yaml"}) {
    if (fs::is_regular_file(yaml)) return read_sensors_yaml(yaml.string());
  }
  return std::nullopt;
}

CameraInfo camera_info(const PassState& p, double rate_hz, std::vector<std::string>& notes) {
  CameraInfo info;
  info.rate_hz = rate_hz;
  if (p.first_image) {
    info.width = p.first_image->width;
    info.height = p.first_image->height;
  }
  if (!p.camera_info) {
    notes.push_back("camera: no sensor_msgs/CameraInfo topic: intrinsics unknown (0) unless sensors.yaml gives them");
    return info;
  }
  const sensor_msgs::CameraInfo& ci = *p.camera_info;
  info.fx = ci.K[0], info.fy = ci.K[4], info.cx = ci.K[2], info.cy = ci.K[5];
  if (ci.width > 0) info.width = static_cast<int>(ci.width), info.height = static_cast<int>(ci.height);
  bool representable =
      ci.D.empty() || ci.distortion_model == "plumb_bob" || ci.distortion_model == "rational_polynomial";
  for (std::size_t k = 4; k < ci.D.size(); ++k) representable = representable && ci.D[k] == 0.0;
  if (representable) {
    for (std::size_t k = 0; k < 4 && k < ci.D.size(); ++k) info.distortion[k] = ci.D[k];
  } else {
    notes.push_back("camera: distortion model '" + ci.distortion_model +
                    "' has terms CameraInfo cannot hold (k1 k2 p1 p2 only): distortion left 0");
  }
  return info;
}

// The wheel odometry's child frame and the GNSS antenna: /tf_static, else the sensors.yaml, else
// left unknown with a note (the navigator then takes the body frame).
void place_mountings(const PassState& p, const std::optional<SensorsInfo>& yaml, const std::string& body,
                     DatasetContents& c) {
  const auto place = [&](const char* name, const std::string& frame, const std::optional<MountingInfo>& from_yaml,
                         std::optional<MountingInfo>& out) {
    if (auto T = p.frames.find(body, frame)) {
      out = MountingInfo{*T};
    } else if (from_yaml) {
      out = from_yaml;
    } else {
      c.notes.push_back(std::string(name) + ": frame '" + frame + "' not related to the body frame '" + body +
                        "' by /tf_static or a sensors.yaml (" + name + "0): mounting unknown, the body frame's taken");
    }
  };
  if (!c.odometry.empty())
    place("odometry", p.odometry_child, yaml ? yaml->odometry : std::nullopt, c.sensors.odometry);
  if (!c.gnss.empty()) place("gnss", p.gnss.frame, yaml ? yaml->gnss : std::nullopt, c.sensors.gnss);
}

// White-noise densities from the messages' mean per-sample variances: σ_sample = N √rate, so
// N = σ_sample / √rate (the bag carries no other noise figures).
void noise_from_covariances(const PassState& p, ImuInfo& info, std::vector<std::string>& notes) {
  if (p.gyro_covariances == 0 && p.accel_covariances == 0) {
    notes.push_back("imu: noise figures not in the bag (0)");
    return;
  }
  const double rate = info.rate_hz > 0.0 ? info.rate_hz : 1.0;
  if (p.gyro_covariances > 0) {
    info.gyroscope_noise_density = std::sqrt(p.gyro_variance / static_cast<double>(p.gyro_covariances) / rate);
  }
  if (p.accel_covariances > 0) {
    info.accelerometer_noise_density = std::sqrt(p.accel_variance / static_cast<double>(p.accel_covariances) / rate);
  }
  notes.push_back(
      fmt::format("imu: noise densities from the messages' covariances at {:.4g} Hz: gyroscope {:.3g} "
                  "rad/s/sqrt(Hz), accelerometer {:.3g} m/s^2/sqrt(Hz) (bias random walks not in the bag)",
                  rate, info.gyroscope_noise_density, info.accelerometer_noise_density));
}

// T_body_sensor of each sensor: /tf_static, else a sensors.yaml beside the bag, else identity.
void place_sensors(const std::string& path, const std::string& sensors_file, const PassState& p, DatasetContents& c) {
  const std::string body = !c.imu.empty() ? p.imu.frame : !c.lidar.empty() ? p.lidar.frame : p.camera.frame;
  const std::optional<SensorsInfo> yaml = sensors_beside(path, sensors_file);
  const auto place = [&](const char* name, const TopicClock& clock, const std::optional<SE3>& from_yaml) {
    if (auto T = p.frames.find(body, clock.frame)) return *T;
    if (from_yaml) return *from_yaml;
    c.notes.push_back(std::string(name) + ": frame '" + clock.frame + "' not related to the body frame '" + body +
                      "' by /tf_static or a sensors.yaml beside the bag: T_body_sensor = identity");
    return SE3();
  };
  if (c.imu.empty() && c.lidar.empty() && c.camera.empty()) return;
  place_mountings(p, yaml, body, c);
  c.notes.push_back("body frame: '" + body + "' (the frame of the " +
                    (!c.imu.empty()     ? "IMU"
                     : !c.lidar.empty() ? "LiDAR"
                                        : "camera") +
                    " messages)");
  if (!c.imu.empty()) {
    ImuInfo info = yaml && yaml->imu ? *yaml->imu : ImuInfo{};
    info.rate_hz = median_rate_hz(p.imu_times, info.rate_hz);
    info.T_body_sensor = SE3();
    if (!(yaml && yaml->imu)) noise_from_covariances(p, info, c.notes);
    c.sensors.imu = info;
  }
  if (!c.lidar.empty()) {
    LidarInfo info = yaml && yaml->lidar ? *yaml->lidar : LidarInfo{};
    info.rate_hz = median_rate_hz(c.lidar, info.rate_hz);
    info.T_body_sensor =
        place("lidar", p.lidar, yaml && yaml->lidar ? std::optional<SE3>(yaml->lidar->T_body_sensor) : std::nullopt);
    c.sensors.lidar = info;
  }
  if (!c.camera.empty()) {
    CameraInfo info = yaml && yaml->camera && !p.camera_info ? *yaml->camera : camera_info(p, 0.0, c.notes);
    info.rate_hz = median_rate_hz(c.camera, info.rate_hz);
    info.T_body_sensor = place("camera", p.camera,
                               yaml && yaml->camera ? std::optional<SE3>(yaml->camera->T_body_sensor) : std::nullopt);
    c.sensors.camera = info;
  }
}

void add_notes(const ChosenTopics& t, const PassState& p, DatasetContents& c) {
  for (const TopicClock* clock : {&p.imu, &p.lidar, &p.camera, &p.odometry, &p.groundtruth, &p.gnss}) {
    clock->note_repeats(c.notes);
  }
  if (t.imu.empty())
    c.notes.push_back("no sensor_msgs/Imu topic: no IMU");
  else if (c.imu_orientation.empty())
    c.notes.push_back("imu: " + t.imu + " (no orientation; covariances not used)");
  else
    c.notes.push_back("imu: " + t.imu + " (orientation of " + std::to_string(c.imu_orientation.size()) +
                      " messages in imu_orientation(); angular-rate and acceleration covariances not used)");
  if (t.lidar.empty())
    c.notes.push_back("no sensor_msgs/PointCloud2 topic: no LiDAR");
  else if (p.first_cloud) {
    const auto unused = unused_cloud_fields(*p.first_cloud);
    c.notes.push_back("lidar: " + t.lidar + " (point times relative to the header stamp" +
                      (unused.empty() ? std::string(")") : "; fields not used: " + join(unused) + ")"));
  }
  if (t.camera.empty()) c.notes.push_back("no sensor_msgs/Image or CompressedImage topic: no camera");
  if (!t.odometry.empty()) {
    c.notes.push_back("odometry: " + t.odometry + " (frame '" + p.odometry.frame +
                      "'), in odometry(), not ground truth");
  }
  if (t.groundtruth.empty())
    c.notes.push_back("no ground truth topic");
  else
    c.notes.push_back("ground truth: " + t.groundtruth + " (" + p.groundtruth_type + ", world frame '" +
                      p.groundtruth.frame + "'), taken as the body's pose");
  if (!t.gnss.empty()) c.notes.push_back("gnss: " + t.gnss + ", in gnss()");
  if (p.fixes_without_fix > 0) {
    c.notes.push_back("gnss: " + std::to_string(p.fixes_without_fix) + " messages without a fix left out");
  }
  if (p.bad_quaternions > 0) {
    c.notes.push_back(std::to_string(p.bad_quaternions) + " orientations were unset (zero quaternion): identity used");
  }
}

}  // namespace

DatasetContents read_rosbag(const std::string& path, const DatasetOptions& options) {
  const RosbagTopics& wanted = options.topics;
  auto source = std::make_shared<BagSource>();
  source->path = path;
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException&) {
    throw FileError(path, "the bag has no index (recording interrupted?); `rosbag reindex` rebuilds it");
  } catch (const ros::Exception& e) {
    throw FileError(path, std::string("cannot open the ROS 1 bag: ") + e.what() +
                              " (a truncated bag loses the index at its end; `rosbag reindex` rebuilds it)");
  }
  DatasetContents c;
  c.layout = DatasetLayout::rosbag;
  c.lidar_format = ScanFormat::rosbag;

  TopicTypes types;
  {
    rosbag::View all(bag);
    for (const rosbag::ConnectionInfo* info : all.getConnections()) types.emplace(info->topic, info->datatype);
  }
  const ChosenTopics t = choose_topics(types, wanted, path, c.notes);
  source->lidar_topic = t.lidar;
  source->camera_topic = t.camera;
  source->camera_compressed = !t.camera.empty() && types.at(t.camera) == kCompressed;

  PassState p;
  p.imu_samples.held_bytes = p.orientations.held_bytes = p.odometry_samples.held_bytes = options.bag_held_bytes;
  p.groundtruth_states.held_bytes = p.fixes.held_bytes = options.bag_held_bytes;
  p.imu.topic = t.imu, p.lidar.topic = t.lidar, p.camera.topic = t.camera, p.odometry.topic = t.odometry;
  p.groundtruth.topic = t.groundtruth, p.gnss.topic = t.gnss;
  read_messages(bag, t, path, *source, p, c);
  c.imu = bag_imu_series(source, t.imu, std::move(p.imu_samples));
  c.imu_orientation = bag_imu_orientation_series(source, t.imu, std::move(p.orientations));
  c.odometry = bag_odometry_series(source, t.odometry, std::move(p.odometry_samples));
  c.groundtruth = bag_groundtruth_series(source, t.groundtruth, std::move(p.groundtruth_states));
  c.gnss = bag_gnss_series(source, t.gnss, std::move(p.fixes));
  add_notes(t, p, c);
  place_sensors(path, options.sensors_file, p, c);
  c.bag = std::move(source);
  return c;
}

}  // namespace fednav::io::detail

#endif  // FEDNAV_HAVE_ROSBAG
