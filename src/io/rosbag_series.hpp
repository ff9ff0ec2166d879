#pragma once
// The small topics of a ROS 1 bag (IMU, the IMU's orientation, wheel odometry, ground truth, GNSS
// fixes) as series: the message-to-sample conversions shared by the pass at open
// (src/io/rosbag_dataset.cpp) and by the readers that decode a topic again at each pass, so that a
// run holds a few messages of each topic, not the bag. ROS headers: include only from
// src/io/rosbag_*.cpp.

#include <fednav/core/error.hpp>
#include <fednav/core/nav_state.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/io/odometry_gnss.hpp>
#include <fednav/io/sample_series.hpp>

#include "io/rosbag_source.hpp"

#include <geometry_msgs/Point.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/Vector3.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/message_instance.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <std_msgs/Header.h>

#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fednav::io::detail {

/// Seconds with nanosecond digits, for messages.
std::string bag_seconds(Time t);
/// A frame id without the leading '/' of older drivers.
std::string frame_name(std::string frame);

/// Stamps of one topic must not go back; a repeated stamp is dropped (and counted).
struct TopicClock {
  std::string topic;
  Time last = -std::numeric_limits<double>::infinity();
  std::size_t messages = 0, repeats = 0;
  std::string frame;  ///< the frame_id of the first message

  /// True for a message to use; false for a repeated stamp. Throws FileError for a stamp that goes back.
  bool accept(const std_msgs::Header& h, const std::string& path);
  /// A note of the repeats left out, if any.
  void note_repeats(std::vector<std::string>& notes) const;
};

/// A message decoded as `Message`; FileError when its definition does not match.
template <typename Message>
boost::shared_ptr<Message> instantiate(const rosbag::MessageInstance& m, const std::string& path) {
  boost::shared_ptr<Message> msg = m.instantiate<Message>();
  if (!msg) {
    throw FileError(path, "topic " + m.getTopic() + ": a " + m.getDataType() + " message does not match the " +
                              ros::message_traits::DataType<Message>::value() + " definition (MD5 " + m.getMD5Sum() +
                              ")");
  }
  return msg;
}

/// A unit quaternion; an unset one (all zero) is the identity, counted in `bad`.
Eigen::Quaterniond quaternion(const geometry_msgs::Quaternion& q, std::size_t& bad);
inline Eigen::Vector3d vec(const geometry_msgs::Vector3& v) { return {v.x, v.y, v.z}; }
inline Eigen::Vector3d vec(const geometry_msgs::Point& v) { return {v.x, v.y, v.z}; }

ImuSample imu_sample(const sensor_msgs::Imu& msg);
/// The orientation of an Imu message, when it has one (REP 145: covariance[0] = −1 says none; an
/// all-zero quaternion is unset).
std::optional<ImuOrientation> imu_orientation(const sensor_msgs::Imu& msg);
OdometrySample odometry_sample(const nav_msgs::Odometry& msg, std::size_t& bad_quaternions);
/// A fix; nothing for a message without one (status below STATUS_FIX, or no latitude/longitude).
std::optional<GnssFix> gnss_fix(const sensor_msgs::NavSatFix& msg);
/// Ground truth from a PoseStamped, a TransformStamped or an Odometry (which adds the velocities);
/// nothing for a repeated stamp.
std::optional<NavState> groundtruth_state(const rosbag::MessageInstance& m, const std::string& path, TopicClock& clock,
                                          std::size_t& bad_quaternions);

/// A topic's samples as the pass at open found them: their count and time span, and the samples
/// themselves while they take at most `held_bytes` (DatasetOptions::bag_held_bytes). Held, a series
/// costs its memory; read from the bag at each pass, it costs decompressing the chunks again (a
/// second time while the scans and images are read): a short recording is held, a long one streams.
template <class T>
struct BagSamples {
  std::size_t held_bytes = 0;
  std::size_t count = 0;
  Time first = 0.0, last = 0.0;
  std::vector<T> held;
  bool streamed = false;  // more than held_bytes: nothing held

  void add(const T& sample) {
    if (count++ == 0) first = sample.time;
    last = sample.time;
    if (streamed) return;
    if ((held.size() + 1) * sizeof(T) > held_bytes) {
      streamed = true;
      held = {};
      return;
    }
    held.push_back(sample);
  }
};

/// The samples of `topic` in the bag of `source`: the held ones, or decoded again at each pass with
/// the pass at open's checks, ending after as many as that pass counted (a damaged bag's series
/// ends where its readable part does).
SampleSeries<ImuSample> bag_imu_series(const std::shared_ptr<const BagSource>& source, const std::string& topic,
                                       BagSamples<ImuSample> samples);
SampleSeries<ImuOrientation> bag_imu_orientation_series(const std::shared_ptr<const BagSource>& source,
                                                        const std::string& topic, BagSamples<ImuOrientation> samples);
SampleSeries<OdometrySample> bag_odometry_series(const std::shared_ptr<const BagSource>& source,
                                                 const std::string& topic, BagSamples<OdometrySample> samples);
SampleSeries<NavState> bag_groundtruth_series(const std::shared_ptr<const BagSource>& source, const std::string& topic,
                                              BagSamples<NavState> samples);
SampleSeries<GnssFix> bag_gnss_series(const std::shared_ptr<const BagSource>& source, const std::string& topic,
                                      BagSamples<GnssFix> samples);

}  // namespace fednav::io::detail
