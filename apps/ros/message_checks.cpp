#include "message_checks.hpp"

#include <fednav/core/error.hpp>

#include "io/ros_decode.hpp"

#include <ros/console.h>
#include <ros/time.h>

#include <cmath>
#include <cstdio>

namespace fednav::ros_node {
namespace {

std::string fixed(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", x);
  return text;
}

bool finite(const geometry_msgs::Vector3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string where(const std_msgs::Header& h) { return "message stamped " + fixed(seconds_of(h.stamp)) + " s"; }

// The decoders throw FileError naming the topic (as the file) and the message.
template <typename Decode>
auto decoded(Decode&& decode) -> Checked<decltype(decode())> {
  try {
    return decode();
  } catch (const Error& e) {
    return Rejection{"undecodable", e.what()};
  }
}

}  // namespace

Time seconds_of(const ros::Time& t) { return from_nanoseconds(static_cast<std::int64_t>(t.toNSec())); }

std::optional<Rejection> check_header(const std_msgs::Header& header, const ros::Time& now,
                                      const std::string& expected_frame, const MessageChecks& checks) {
  if (!expected_frame.empty() && header.frame_id != expected_frame)
    return Rejection{"wrong frame", "frame_id '" + header.frame_id + "', expected '" + expected_frame + "'"};
  if (now.isZero()) return std::nullopt;
  const double ahead = seconds_of(header.stamp) - seconds_of(now);
  if (ahead > checks.max_future)
    return Rejection{"stamp in the future",
                     "stamp " + fixed(ahead) + " s ahead of the clock (limit " + fixed(checks.max_future) + " s)"};
  if (-ahead > checks.max_age)
    return Rejection{"stamp in the past",
                     "stamp " + fixed(-ahead) + " s behind the clock (limit " + fixed(checks.max_age) + " s)"};
  return std::nullopt;
}

Checked<ImuSample> to_imu(const sensor_msgs::Imu& msg) {
  if (!finite(msg.angular_velocity) || !finite(msg.linear_acceleration))
    return Rejection{"non-finite field", where(msg.header) + ": angular_velocity or linear_acceleration is NaN/inf"};
  ImuSample s;
  s.time = seconds_of(msg.header.stamp);
  s.angular_velocity = {msg.angular_velocity.x, msg.angular_velocity.y, msg.angular_velocity.z};
  s.specific_force = {msg.linear_acceleration.x, msg.linear_acceleration.y, msg.linear_acceleration.z};
  return s;
}

Checked<LidarScan> to_scan(const sensor_msgs::PointCloud2& msg, const std::string& topic) {
  Checked<LidarScan> scan = decoded([&] { return io::detail::decode_point_cloud(msg, topic, where(msg.header)); });
  if (const auto* s = std::get_if<LidarScan>(&scan); s && s->points.empty())
    return Rejection{"no finite point", where(msg.header) + ": every point is NaN/inf (or the cloud is empty)"};
  return scan;
}

Checked<CameraFrame> to_frame(const sensor_msgs::Image& msg, const std::string& topic) {
  return decoded([&] { return io::detail::decode_image(msg, topic, where(msg.header)); });
}

Checked<CameraFrame> to_frame(const sensor_msgs::CompressedImage& msg, const std::string& topic) {
  return decoded([&] { return io::detail::decode_compressed_image(msg, topic, where(msg.header)); });
}

void DropLog::drop(const std::string& topic, const Rejection& why) {
  Entry& e = entries_[{topic, why.kind}];
  ++e.count;
  const double now = ros::WallTime::now().toSec();
  if (now - e.last_logged < period_) return;
  e.last_logged = now;
  ROS_WARN("%s: message dropped (%s): %s [%zu dropped for this reason so far; logged at most every %.0f s]",
           topic.c_str(), why.kind.c_str(), why.detail.c_str(), e.count, period_);
}

std::size_t DropLog::count(const std::string& topic) const {
  std::size_t n = 0;
  for (const auto& [key, e] : entries_)
    if (key.first == topic) n += e.count;
  return n;
}

std::size_t DropLog::total() const {
  std::size_t n = 0;
  for (const auto& [key, e] : entries_) n += e.count;
  return n;
}

}  // namespace fednav::ros_node
