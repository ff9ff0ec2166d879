// ROS 1 bags written from a dataset, and trajectories as odometry bags (io/rosbag_writer.hpp).
#include <fednav/core/error.hpp>
#include <fednav/io/rosbag_writer.hpp>
#include <fednav/io/sensors_yaml.hpp>

#include <filesystem>

#if FEDNAV_HAVE_ROSBAG
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/MagneticField.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <variant>
#include <vector>
#endif

namespace fednav::io {

std::string sensors_yaml_beside(const std::string& bag_path) {
  return std::filesystem::path(bag_path).replace_extension(".sensors.yaml").string();
}

#if FEDNAV_HAVE_ROSBAG
namespace {

// The nanosecond of a time, as the fednav layout stores it.
ros::Time stamp(Time t) {
  ros::Time r;
  r.fromNSec(static_cast<std::uint64_t>(std::llround(t * 1e9)));
  return r;
}

// The receive time of a message: its stamp, but a bag refuses time 0 (a simulation starts there;
// the header keeps 0).
ros::Time received(Time t) { return std::max(stamp(t), ros::TIME_MIN); }

geometry_msgs::Pose pose_message(const SE3& T) {
  geometry_msgs::Pose p;
  const Eigen::Vector3d t = T.translation();
  const Eigen::Quaterniond q = T.rotation().quaternion();
  p.position.x = t.x(), p.position.y = t.y(), p.position.z = t.z();
  p.orientation.w = q.w(), p.orientation.x = q.x(), p.orientation.y = q.y(), p.orientation.z = q.z();
  return p;
}

geometry_msgs::TransformStamped transform_message(const std::string& parent, const std::string& child, const SE3& T,
                                                  Time t) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = stamp(t);
  m.header.frame_id = parent;
  m.child_frame_id = child;
  const geometry_msgs::Pose p = pose_message(T);
  m.transform.translation.x = p.position.x, m.transform.translation.y = p.position.y;
  m.transform.translation.z = p.position.z;
  m.transform.rotation = p.orientation;
  return m;
}

sensor_msgs::Imu imu_message(const ImuSample& s, const std::string& frame) {
  sensor_msgs::Imu m;
  m.header.stamp = stamp(s.time);
  m.header.frame_id = frame;
  m.orientation_covariance[0] = -1.0;  // REP 145: no orientation estimate
  m.angular_velocity.x = s.angular_velocity.x(), m.angular_velocity.y = s.angular_velocity.y();
  m.angular_velocity.z = s.angular_velocity.z();
  m.linear_acceleration.x = s.specific_force.x(), m.linear_acceleration.y = s.specific_force.y();
  m.linear_acceleration.z = s.specific_force.z();
  return m;
}

sensor_msgs::PointField field(const std::string& name, std::uint32_t offset, std::uint8_t type) {
  sensor_msgs::PointField f;
  f.name = name, f.offset = offset, f.datatype = type, f.count = 1;
  return f;
}

// The Velodyne driver's point layout: x y z intensity (float32), ring (uint16), time (float32 s).
sensor_msgs::PointCloud2 cloud_message(const LidarScan& scan, const std::string& frame) {
  constexpr std::uint32_t kStep = 22;
  using F = sensor_msgs::PointField;
  sensor_msgs::PointCloud2 c;
  c.header.stamp = stamp(scan.time);
  c.header.frame_id = frame;
  c.height = 1;
  c.width = static_cast<std::uint32_t>(scan.points.size());
  c.fields = {field("x", 0, F::FLOAT32),          field("y", 4, F::FLOAT32),    field("z", 8, F::FLOAT32),
              field("intensity", 12, F::FLOAT32), field("ring", 16, F::UINT16), field("time", 18, F::FLOAT32)};
  c.point_step = kStep;
  c.row_step = kStep * c.width;
  c.is_dense = true;
  c.data.resize(static_cast<std::size_t>(c.row_step));
  std::uint8_t* out = c.data.data();
  for (const LidarPoint& p : scan.points) {
    std::memcpy(out + 0, &p.x, 4), std::memcpy(out + 4, &p.y, 4), std::memcpy(out + 8, &p.z, 4);
    std::memcpy(out + 12, &p.intensity, 4), std::memcpy(out + 16, &p.ring, 2), std::memcpy(out + 18, &p.time_offset, 4);
    out += kStep;
  }
  return c;
}

// A driver publishes a sweep once its last point is in.
Time sweep_end(const LidarScan& scan) {
  float last = 0.0f;
  for (const LidarPoint& p : scan.points) last = std::max(last, p.time_offset);
  return scan.time + static_cast<double>(last);
}

sensor_msgs::Image image_message(const CameraFrame& frame, const std::string& frame_id) {
  sensor_msgs::Image m;
  m.header.stamp = stamp(frame.time);
  m.header.frame_id = frame_id;
  m.width = static_cast<std::uint32_t>(frame.width);
  m.height = static_cast<std::uint32_t>(frame.height);
  m.encoding = "mono8";
  m.step = m.width;
  m.data = frame.pixels;
  return m;
}

sensor_msgs::CameraInfo camera_info_message(const CameraInfo& c, Time t, const std::string& frame_id) {
  sensor_msgs::CameraInfo m;
  m.header.stamp = stamp(t);
  m.header.frame_id = frame_id;
  m.width = static_cast<std::uint32_t>(c.width);
  m.height = static_cast<std::uint32_t>(c.height);
  m.distortion_model = "plumb_bob";
  m.D = {c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3], 0.0};
  m.K = {c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0};
  m.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  m.P = {c.fx, 0.0, c.cx, 0.0, 0.0, c.fy, c.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  return m;
}

// Ground truth of the body as the pose of the IMU frame (the reader's body), its velocity in that
// frame (nav_msgs/Odometry's twist is in the child frame).
nav_msgs::Odometry groundtruth_message(const NavState& s, const SE3& T_body_imu, const RosbagWriteOptions& o) {
  nav_msgs::Odometry m;
  m.header.stamp = stamp(s.time);
  m.header.frame_id = o.world_frame;
  m.child_frame_id = o.body_frame;
  const SE3 T_world_imu = s.T_world_body * T_body_imu;
  m.pose.pose = pose_message(T_world_imu);
  const Eigen::Vector3d v_imu = T_world_imu.rotation().inverse() * s.v_world;
  m.twist.twist.linear.x = v_imu.x(), m.twist.twist.linear.y = v_imu.y(), m.twist.twist.linear.z = v_imu.z();
  return m;
}

sensor_msgs::MagneticField mag_message(const MagnetometerSample& s, const std::string& frame) {
  sensor_msgs::MagneticField m;
  m.header.stamp = stamp(s.time);
  m.header.frame_id = frame;
  m.magnetic_field.x = 1e-6 * s.field.x(), m.magnetic_field.y = 1e-6 * s.field.y();
  m.magnetic_field.z = 1e-6 * s.field.z();
  return m;
}

// The extrinsics relative to the IMU, whose frame the reader takes as the body.
tf2_msgs::TFMessage static_transforms(const SensorsInfo& s, const SE3& T_imu_body, Time t,
                                      const RosbagWriteOptions& o) {
  tf2_msgs::TFMessage tf;
  if (s.lidar)
    tf.transforms.push_back(transform_message(o.body_frame, o.lidar_frame, T_imu_body * s.lidar->T_body_sensor, t));
  if (s.camera)
    tf.transforms.push_back(transform_message(o.body_frame, o.camera_frame, T_imu_body * s.camera->T_body_sensor, t));
  return tf;
}

Time first_time(const Dataset& d) {
  Time t = std::numeric_limits<double>::infinity();
  if (!d.imu_series().empty()) t = std::min(t, d.imu_series().first_time());
  if (!d.lidar_index().empty()) t = std::min(t, d.lidar_index().front().time);
  if (!d.camera_index().empty()) t = std::min(t, d.camera_index().front().time);
  return std::isfinite(t) ? t : 0.0;
}

// The magnetometer and the ground truth, written into the stream's gaps. Every message goes into
// the bag in time order across topics: a reader that walks the bag in time order (rosbag::View)
// then decompresses each chunk once, where a topic written whole before the others would make it
// decompress a chunk per message.
class SideTopics {
 public:
  SideTopics(rosbag::Bag& bag, const Dataset& dataset, const SE3& T_body_imu, const RosbagWriteOptions& o)
      : bag_(bag),
        mag_reader_(dataset.magnetometer_series().reader()),
        truth_reader_(dataset.groundtruth_series().reader()),
        mag_(mag_reader_->next()),
        truth_(truth_reader_->next()),
        T_body_imu_(T_body_imu),
        o_(o) {}

  /// Writes the messages stamped at or before `until` not written yet, in time order.
  void write_until(Time until) {
    while (mag_ || truth_) {
      const Time t_mag = mag_ ? mag_->time : kNever;
      const Time t_truth = truth_ ? truth_->time : kNever;
      if (std::min(t_mag, t_truth) > until) return;
      if (t_mag <= t_truth) {
        bag_.write(o_.mag_topic, received(t_mag), mag_message(*mag_, o_.body_frame));
        mag_ = mag_reader_->next();
      } else {
        bag_.write(o_.groundtruth_topic, received(t_truth), groundtruth_message(*truth_, T_body_imu_, o_));
        truth_ = truth_reader_->next();
      }
    }
  }

 private:
  static constexpr Time kNever = std::numeric_limits<double>::infinity();
  rosbag::Bag& bag_;
  std::unique_ptr<SampleReader<MagnetometerSample>> mag_reader_;
  std::unique_ptr<SampleReader<NavState>> truth_reader_;
  std::optional<MagnetometerSample> mag_;  // the next sample of each, read ahead
  std::optional<NavState> truth_;
  SE3 T_body_imu_;
  const RosbagWriteOptions& o_;
};

Time stream_time(const Measurement& m) {
  return std::visit([](const auto& x) { return x.time; }, m);
}

void write_all(rosbag::Bag& bag, const Dataset& dataset, const RosbagWriteOptions& o, RosbagWriteResult& r) {
  const SensorsInfo& sensors = dataset.sensors();
  const SE3 T_body_imu = sensors.imu ? sensors.imu->T_body_sensor : SE3();
  const Time t0 = first_time(dataset);
  bag.write("/tf_static", received(t0), static_transforms(sensors, T_body_imu.inverse(), t0, o));
  SideTopics side(bag, dataset, T_body_imu, o);
  // The stream is read once, a scan or image at a time.
  DatasetStream stream = dataset.stream();
  while (auto m = stream.next()) {
    side.write_until(stream_time(*m));
    if (const auto* imu = std::get_if<ImuSample>(&*m)) {
      bag.write(o.imu_topic, received(imu->time), imu_message(*imu, o.body_frame));
      ++r.imu;
    } else if (const auto* scan = std::get_if<LidarScan>(&*m)) {
      bag.write(o.lidar_topic, received(sweep_end(*scan)), cloud_message(*scan, o.lidar_frame));
      ++r.lidar;
    } else if (const auto* frame = std::get_if<CameraFrame>(&*m)) {
      bag.write(o.camera_topic, received(frame->time), image_message(*frame, o.camera_frame));
      if (sensors.camera)
        bag.write(o.camera_info_topic, received(frame->time),
                  camera_info_message(*sensors.camera, frame->time, o.camera_frame));
      ++r.camera;
    }
  }
  side.write_until(std::numeric_limits<double>::infinity());
  r.mag = dataset.magnetometer_series().size();
  r.groundtruth = dataset.groundtruth_series().size();
}

}  // namespace

RosbagWriteResult write_rosbag(const Dataset& dataset, const std::string& path, const RosbagWriteOptions& options) {
  RosbagWriteResult result;
  // When a write fails (a full disk: roslz4 then reports "compression error"), rosbag::Bag's
  // destructor closes the bag, which writes the chunk again and throws from a destructor, ending
  // the program. An open Bag is abandoned instead (its memory and file handle are not reclaimed)
  // and the error reported.
  auto bag = std::make_unique<rosbag::Bag>();
  try {
    bag->open(path, rosbag::bagmode::Write);
    bag->setCompression(options.lz4 ? rosbag::compression::LZ4 : rosbag::compression::Uncompressed);
    write_all(*bag, dataset, options, result);
    bag->close();
  } catch (const rosbag::BagException& e) {
    if (bag->isOpen()) (void)bag.release();  // not opened: its destructor writes nothing
    throw FileError(path, std::string("cannot write the bag: ") + e.what());
  }
  result.sensors_yaml = sensors_yaml_beside(path);
  write_sensors_yaml(result.sensors_yaml, dataset.sensors());
  return result;
}

void write_odometry_bag(const std::string& path, const std::vector<OdometryTrack>& tracks, const std::string& frame,
                        const std::string& child_frame) {
  try {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (const OdometryTrack& track : tracks) {
      for (std::size_t i = 0; i < track.trajectory->size(); ++i) {
        nav_msgs::Odometry m;
        m.header.stamp = stamp(track.trajectory->time(i));
        m.header.frame_id = frame;
        m.child_frame_id = child_frame;
        m.pose.pose = pose_message(track.trajectory->pose(i));
        bag.write(track.topic, received(track.trajectory->time(i)), m);
      }
    }
    bag.close();
  } catch (const rosbag::BagException& e) {
    throw FileError(path, std::string("cannot write the bag: ") + e.what());
  }
}

#else

RosbagWriteResult write_rosbag(const Dataset&, const std::string& path, const RosbagWriteOptions&) {
  throw FileError(path, "fednav was built without ROS 1 bag support: cannot write a bag");
}

void write_odometry_bag(const std::string& path, const std::vector<OdometryTrack>&, const std::string&,
                        const std::string&) {
  throw FileError(path, "fednav was built without ROS 1 bag support: cannot write a bag");
}

#endif  // FEDNAV_HAVE_ROSBAG

}  // namespace fednav::io
