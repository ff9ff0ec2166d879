// The LiDAR odometry on the real MulRan Riverside02 keyframes (Ouster OS1-64, outdoors, 0.4-21 s
// and 2-8 m apart, ../shared/data/lidar): recovering from a stop that the constant-velocity model
// extrapolates tens of metres, and from a deliberately poor prediction.
#include <fednav/io/dataset.hpp>
#include <fednav/lidar/odometry.hpp>

#include "support/test_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>

namespace fednav::lidar {
namespace {

constexpr const char* kKeyframes = "lidar/mulran_riverside02_keyframes";

// The reference's motion from scan `from` to scan `to` against the odometry's.
struct MotionError {
  double translation = 0.0;  // m
  double rotation = 0.0;     // rad
};

MotionError motion_error(const io::Dataset& d, std::size_t from, std::size_t to, const SE3& T_from, const SE3& T_to) {
  const SE3 reference = d.groundtruth()[from].T_world_body.inverse() * d.groundtruth()[to].T_world_body;
  const SE3 estimate = T_from.inverse() * T_to;
  const SE3 error = reference.inverse() * estimate;
  return {error.translation().norm(), error.rotation().angle()};
}

TEST(RealKeyframes, RecoverFromAStopThatConstantVelocityExtrapolates) {
  FEDNAV_REQUIRE_SHARED_DATA(std::string(kKeyframes) + "/times.txt");
  const io::Dataset d = io::Dataset::open(test::shared_data(kKeyframes));
  // Scans 52-62: the car drives at 5 m/s, stands for 21 s and 16 s (scans 57, 58: 0.6 and 1.4 m
  // further), then drives on. Without a prediction the constant velocity puts scan 57 39 m ahead.
  // Scan 62 ends 0.45-0.5 m short of the reference along the road, wherever ICP stops (its
  // longitudinal constraint is weak): the bound leaves room above that.
  constexpr std::size_t first = 52, last = 62;
  ASSERT_GT(d.lidar_index()[57].time - d.lidar_index()[56].time, 20.0);
  Odometry odometry({}, SE3(), d.groundtruth()[first].T_world_body);
  SE3 T_first;
  for (std::size_t i = first; i <= last; ++i) {
    const OdometryResult r = odometry.process(d.load_lidar_scan(i));
    ASSERT_TRUE(r.valid) << "scan " << i << ": " << r.status;
    if (i == first) T_first = r.T_world_body;
    if (i > first) {
      const MotionError e = motion_error(d, first, i, T_first, r.T_world_body);
      EXPECT_LT(e.translation, 0.55) << "scan " << i << " (" << to_string(r.outcome) << ")";
      EXPECT_LT(e.rotation, 0.02) << "scan " << i;
    }
  }
}

TEST(RealKeyframes, RecoverTheMotionFromAPredictionOneMetreAndThirtyDegreesOff) {
  FEDNAV_REQUIRE_SHARED_DATA(std::string(kKeyframes) + "/times.txt");
  const io::Dataset d = io::Dataset::open(test::shared_data(kKeyframes));
  for (const std::size_t k : {10U, 70U}) {
    Odometry odometry({}, SE3(), d.groundtruth()[k].T_world_body);
    ASSERT_TRUE(odometry.process(d.load_lidar_scan(k)).valid);
    const SE3 truth = d.groundtruth()[k + 1].T_world_body;
    MotionPrediction poor;
    poor.T_world_body =
        truth * SE3(SO3::exp(Eigen::Vector3d(0.0, 0.0, 30.0 * M_PI / 180.0)), Eigen::Vector3d(1.0, 0.0, 0.0));
    poor.position_sigma = 1.0;
    poor.rotation_sigma = 30.0 * M_PI / 180.0;
    const OdometryResult r = odometry.process(d.load_lidar_scan(k + 1), poor);
    ASSERT_TRUE(r.valid) << "scan " << k + 1 << ": " << r.status;
    const MotionError e = motion_error(d, k, k + 1, d.groundtruth()[k].T_world_body, r.T_world_body);
    EXPECT_LT(e.translation, 0.3) << "scan " << k + 1 << " (" << to_string(r.outcome) << ")";
    EXPECT_LT(e.rotation, 0.02) << "scan " << k + 1;
  }
}

}  // namespace
}  // namespace fednav::lidar
