// The small topics of a ROS 1 bag as series (rosbag_series.hpp).
#if FEDNAV_HAVE_ROSBAG

#include "io/rosbag_series.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <rosbag/view.h>

#include <algorithm>
#include <cstdio>
#include <deque>
#include <functional>
#include <mutex>
#include <utility>

namespace fednav::io::detail {

std::string bag_seconds(Time t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9f", t);
  return buf;
}

std::string frame_name(std::string frame) {
  if (!frame.empty() && frame.front() == '/') frame.erase(0, 1);
  return frame;
}

bool TopicClock::accept(const std_msgs::Header& h, const std::string& path) {
  const Time t = to_seconds(h.stamp);
  if (messages++ == 0) frame = frame_name(h.frame_id);
  if (t < last) {
    throw FileError(path, "topic " + topic + ": header stamps go back at message " + std::to_string(messages - 1) +
                              " (" + bag_seconds(t) + " s after " + bag_seconds(last) + " s)");
  }
  if (t == last) {
    ++repeats;
    return false;
  }
  last = t;
  return true;
}

void TopicClock::note_repeats(std::vector<std::string>& notes) const {
  if (repeats > 0) {
    notes.push_back("topic " + topic + ": " + std::to_string(repeats) +
                    " messages repeat the previous header stamp and are left out");
  }
}

Eigen::Quaterniond quaternion(const geometry_msgs::Quaternion& q, std::size_t& bad) {
  const Eigen::Quaterniond e(q.w, q.x, q.y, q.z);
  if (!(e.norm() > 1e-6)) {  // an unset orientation (all zero): identity, counted
    ++bad;
    return Eigen::Quaterniond::Identity();
  }
  return e.normalized();
}

ImuSample imu_sample(const sensor_msgs::Imu& msg) {
  return {to_seconds(msg.header.stamp), vec(msg.angular_velocity), vec(msg.linear_acceleration)};
}

std::optional<ImuOrientation> imu_orientation(const sensor_msgs::Imu& msg) {
  const auto& q = msg.orientation;
  const Eigen::Quaterniond e(q.w, q.x, q.y, q.z);
  if (msg.orientation_covariance[0] == -1.0 || !(e.norm() > 1e-6) || !e.coeffs().allFinite()) return std::nullopt;
  ImuOrientation o;
  o.time = to_seconds(msg.header.stamp);
  o.R_ref_imu = SO3(e.normalized());
  o.covariance = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(msg.orientation_covariance.data());
  return o;
}

OdometrySample odometry_sample(const nav_msgs::Odometry& msg, std::size_t& bad_quaternions) {
  OdometrySample o;
  o.time = to_seconds(msg.header.stamp);
  o.T_odom_child = SE3(SO3(quaternion(msg.pose.pose.orientation, bad_quaternions)), vec(msg.pose.pose.position));
  o.linear_velocity = vec(msg.twist.twist.linear);
  o.angular_velocity = vec(msg.twist.twist.angular);
  o.pose_covariance = Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(msg.pose.covariance.data());
  o.twist_covariance = Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(msg.twist.covariance.data());
  return o;
}

std::optional<GnssFix> gnss_fix(const sensor_msgs::NavSatFix& msg) {
  if (msg.status.status < sensor_msgs::NavSatStatus::STATUS_FIX || !std::isfinite(msg.latitude) ||
      !std::isfinite(msg.longitude))
    return std::nullopt;
  GnssFix f;
  f.time = to_seconds(msg.header.stamp);
  f.latitude_deg = msg.latitude;
  f.longitude_deg = msg.longitude;
  f.altitude_m = msg.altitude;
  f.status = static_cast<GnssFix::Status>(std::min<int>(msg.status.status, 2));
  f.position_covariance =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(msg.position_covariance.data());
  f.covariance_type = static_cast<GnssFix::CovarianceType>(std::min<int>(msg.position_covariance_type, 3));
  return f;
}

namespace {

NavState state_from_pose(Time t, const SE3& T_world_body) {
  NavState s;
  s.time = t;
  s.T_world_body = T_world_body;
  return s;
}

}  // namespace

std::optional<NavState> groundtruth_state(const rosbag::MessageInstance& m, const std::string& path, TopicClock& clock,
                                          std::size_t& bad) {
  if (m.getDataType() == ros::message_traits::DataType<geometry_msgs::PoseStamped>::value()) {
    const auto msg = instantiate<geometry_msgs::PoseStamped>(m, path);
    if (!clock.accept(msg->header, path)) return std::nullopt;
    return state_from_pose(to_seconds(msg->header.stamp),
                           SE3(SO3(quaternion(msg->pose.orientation, bad)), vec(msg->pose.position)));
  }
  if (m.getDataType() == ros::message_traits::DataType<geometry_msgs::TransformStamped>::value()) {
    const auto msg = instantiate<geometry_msgs::TransformStamped>(m, path);
    if (!clock.accept(msg->header, path)) return std::nullopt;
    return state_from_pose(to_seconds(msg->header.stamp),
                           SE3(SO3(quaternion(msg->transform.rotation, bad)), vec(msg->transform.translation)));
  }
  const auto msg = instantiate<nav_msgs::Odometry>(m, path);
  if (!clock.accept(msg->header, path)) return std::nullopt;
  NavState s = state_from_pose(to_seconds(msg->header.stamp),
                               SE3(SO3(quaternion(msg->pose.pose.orientation, bad)), vec(msg->pose.pose.position)));
  s.v_world = s.T_world_body.rotation().matrix() * vec(msg->twist.twist.linear);  // twist is in the child frame
  s.angular_velocity_body = vec(msg->twist.twist.angular);
  return s;
}

namespace {

// One pass over a topic through the bag the scans and images are read from (one index in memory
// for all of them). Stops after the samples the pass at open counted. The bag keeps one chunk
// decompressed: samples are read kBatch at a time, so that a pass and the scans and images read
// between its samples do not take turns decompressing the same chunks again and again.
template <class T>
class BagTopicReader final : public SampleReader<T> {
 public:
  using Decode = std::function<std::optional<T>(const rosbag::MessageInstance&, TopicClock&)>;
  static constexpr std::size_t kBatch = 1024;

  BagTopicReader(std::shared_ptr<const BagSource> source, std::string topic, std::size_t count, Decode decode)
      : source_(std::move(source)), count_(count), decode_(std::move(decode)) {
    clock_.topic = std::move(topic);
  }

  std::optional<T> next() override {
    if (ahead_.empty()) read_batch();
    if (ahead_.empty()) return std::nullopt;
    std::optional<T> sample = std::move(ahead_.front());
    ahead_.pop_front();
    return sample;
  }

 private:
  void read_batch() {
    const std::lock_guard lock(source_->mutex);
    try {
      if (!view_) {
        view_ = std::make_unique<rosbag::View>(opened_bag(*source_), rosbag::TopicQuery(clock_.topic));
        it_ = view_->begin();
      } else if (given_ < count_ && it_ != view_->end()) {
        ++it_;  // past the message taken last, only when another is wanted: a damaged bag ends after it
      }
      for (; given_ < count_ && it_ != view_->end(); ++it_) {
        if (std::optional<T> sample = decode_(*it_, clock_)) {
          ahead_.push_back(std::move(*sample));
          if (++given_ == count_ || ahead_.size() == kBatch) return;
        }
      }
    } catch (const ros::Exception& e) {
      throw FileError(source_->path, "topic " + clock_.topic + ": cannot read the message after " +
                                         std::to_string(given_) + " (was the file changed?): " + e.what());
    }
  }

  std::shared_ptr<const BagSource> source_;
  std::size_t count_, given_ = 0;
  Decode decode_;
  TopicClock clock_;
  std::unique_ptr<rosbag::View> view_;
  rosbag::View::iterator it_;  // at the message taken last
  std::deque<T> ahead_;
};

template <class T>
SampleSeries<T> bag_series(const std::shared_ptr<const BagSource>& source, const std::string& topic,
                           BagSamples<T> samples, typename BagTopicReader<T>::Decode decode) {
  if (!samples.streamed) return SampleSeries<T>(std::move(samples.held));
  auto open = [source, topic, count = samples.count, decode = std::move(decode)] {
    return std::make_unique<BagTopicReader<T>>(source, topic, count, decode);
  };
  return SampleSeries<T>(std::move(open), samples.count, samples.first, samples.last);
}

// The series of a topic of `Message`s, each converted by `convert` (nothing: left out), a message
// with a repeated stamp left out first.
template <typename Message, class T, class Convert>
SampleSeries<T> message_series(const std::shared_ptr<const BagSource>& source, const std::string& topic,
                               BagSamples<T> samples, Convert convert) {
  const std::string path = source->path;
  return bag_series<T>(source, topic, std::move(samples),
                       [path, convert](const rosbag::MessageInstance& m, TopicClock& clock) -> std::optional<T> {
                         const auto msg = instantiate<Message>(m, path);
                         if (!clock.accept(msg->header, path)) return std::nullopt;
                         return convert(*msg);
                       });
}

}  // namespace

SampleSeries<ImuSample> bag_imu_series(const std::shared_ptr<const BagSource>& source, const std::string& topic,
                                       BagSamples<ImuSample> samples) {
  return message_series<sensor_msgs::Imu, ImuSample>(
      source, topic, std::move(samples),
      [](const sensor_msgs::Imu& msg) { return std::optional<ImuSample>(imu_sample(msg)); });
}

SampleSeries<ImuOrientation> bag_imu_orientation_series(const std::shared_ptr<const BagSource>& source,
                                                        const std::string& topic, BagSamples<ImuOrientation> samples) {
  return message_series<sensor_msgs::Imu, ImuOrientation>(source, topic, std::move(samples), imu_orientation);
}

SampleSeries<OdometrySample> bag_odometry_series(const std::shared_ptr<const BagSource>& source,
                                                 const std::string& topic, BagSamples<OdometrySample> samples) {
  return message_series<nav_msgs::Odometry, OdometrySample>(
      source, topic, std::move(samples), [](const nav_msgs::Odometry& msg) {
        std::size_t bad = 0;  // counted by the pass at open
        return std::optional<OdometrySample>(odometry_sample(msg, bad));
      });
}

SampleSeries<GnssFix> bag_gnss_series(const std::shared_ptr<const BagSource>& source, const std::string& topic,
                                      BagSamples<GnssFix> samples) {
  return message_series<sensor_msgs::NavSatFix, GnssFix>(source, topic, std::move(samples), gnss_fix);
}

SampleSeries<NavState> bag_groundtruth_series(const std::shared_ptr<const BagSource>& source, const std::string& topic,
                                              BagSamples<NavState> samples) {
  const std::string path = source->path;
  return bag_series<NavState>(source, topic, std::move(samples),
                              [path](const rosbag::MessageInstance& m, TopicClock& clock) {
                                std::size_t bad = 0;  // counted by the pass at open
                                return groundtruth_state(m, path, clock, bad);
                              });
}

}  // namespace fednav::io::detail

#endif  // FEDNAV_HAVE_ROSBAG
