// LiDAR ranges against the analytic distances to the six planes of the box room.
#include <fednav/sim/lidar_model.hpp>
#include <fednav/sim/sensor_suite.hpp>
#include <fednav/sim/world_yaml.hpp>

#include <gtest/gtest.h>

#include <limits>

namespace fednav::sim {
namespace {

// The box room is [0, 6] x [0, 4] x [0, 3]: distance from o along unit d to its inside.
double box_distance(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const Eigen::Vector3d lo(0, 0, 0), hi(6, 4, 3);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) continue;
    const double s = ((d[i] > 0 ? hi[i] : lo[i]) - o[i]) / d[i];
    if (s > 0) best = std::min(best, s);
  }
  return best;
}

struct LidarBoxRoom : ::testing::Test {
  World world = load_world("box_room");
  std::unique_ptr<RayCaster> caster = make_ray_caster(world);
  io::LidarInfo info = default_sensor_suite().lidar;
};

TEST_F(LidarBoxRoom, ExactRangesMatchTheRoomPlanes) {
  LidarModelConfig config;
  config.noise = false;
  LidarSimulator lidar(world, *caster, info, config, 1);
  const SE3 T_world_sensor(SO3::rot_z(0.3) * SO3::rot_x(0.05), Eigen::Vector3d(2.0, 1.5, 1.2));
  const LidarScan scan = lidar.scan(0.0, [&](Time) { return T_world_sensor; });
  ASSERT_GT(scan.points.size(), 0.95 * lidar.rays_per_scan());
  for (const LidarPoint& p : scan.points) {
    const Eigen::Vector3d p_sensor(p.x, p.y, p.z);
    const Eigen::Vector3d d_world = T_world_sensor.rotation() * p_sensor.normalized();
    EXPECT_NEAR(p_sensor.norm(), box_distance(T_world_sensor.translation(), d_world), 2e-5);
    EXPECT_GE(p.intensity, 0.0F);
    EXPECT_LE(p.intensity, 1.0F);
    ASSERT_LT(p.ring, info.beams);
    // Ring r has elevation −15° + 2° r.
    const double elevation = std::asin(p.z / p_sensor.norm()) * 180.0 / 3.141592653589793;
    EXPECT_NEAR(elevation, -15.0 + 2.0 * p.ring, 1e-3);
  }
  // Eq. 1: azimuth 0 (first column, time 0) points along +y.
  EXPECT_EQ(scan.points.front().time_offset, 0.0F);
  EXPECT_NEAR(scan.points.front().x, 0.0F, 1e-5);
  EXPECT_GT(scan.points.front().y, 0.0F);
  EXPECT_NEAR(scan.points.back().time_offset, 0.1F, 1e-3F);
}

TEST_F(LidarBoxRoom, MotionDistortionCastsEachColumnFromItsOwnPose) {
  LidarModelConfig config;
  config.noise = false;
  LidarSimulator lidar(world, *caster, info, config, 1);
  const auto pose = [](Time t) { return SE3(SO3::rot_z(0.5 * t), Eigen::Vector3d(1.0 + 2.0 * t, 2.0, 1.0)); };
  const LidarScan scan = lidar.scan(0.0, pose);
  double largest_shift = 0.0;
  for (const LidarPoint& p : scan.points) {
    const SE3 T = pose(p.time_offset);
    const Eigen::Vector3d p_sensor(p.x, p.y, p.z);
    EXPECT_NEAR(p_sensor.norm(), box_distance(T.translation(), T.rotation() * p_sensor.normalized()), 1e-4);
    largest_shift = std::max(largest_shift, (T.translation() - pose(0).translation()).norm());
  }
  EXPECT_GT(largest_shift, 0.15);  // the sensor moved 0.2 m during the sweep
}

TEST_F(LidarBoxRoom, RangeNoiseHasTheConfiguredSigma) {
  LidarSimulator lidar(world, *caster, info, LidarModelConfig{}, 3);
  const SE3 T(SO3(), Eigen::Vector3d(3.0, 2.0, 1.5));
  const LidarScan scan = lidar.scan(0.0, [&](Time) { return T; });
  double sum2 = 0.0;
  for (const LidarPoint& p : scan.points) {
    const Eigen::Vector3d ps(p.x, p.y, p.z);
    const double e = ps.norm() - box_distance(T.translation(), ps.normalized());
    sum2 += e * e;
  }
  const double sigma = std::sqrt(sum2 / static_cast<double>(scan.points.size()));
  EXPECT_NEAR(sigma, info.range_noise_sigma, 0.05 * info.range_noise_sigma);
  const double kept = static_cast<double>(scan.points.size()) / static_cast<double>(lidar.rays_per_scan());
  EXPECT_NEAR(kept, 0.99, 0.005);  // 1 % dropouts
}

}  // namespace
}  // namespace fednav::sim
