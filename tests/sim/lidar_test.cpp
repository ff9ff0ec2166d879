// The LiDAR model: exact ranges against the analytic planes of the box room, then each sensor
// effect (range noise σ(R, θ), beam divergence at edges, reflectivity dropouts, glass, people)
// present when on, absent when off and of the configured size.
#include <fednav/sim/lidar_model.hpp>
#include <fednav/sim/people.hpp>
#include <fednav/sim/sensor_suite.hpp>
#include <fednav/sim/world_yaml.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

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
  LidarSimulator lidar(world, *caster, info, LidarModelConfig::ideal(), 1);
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
  LidarSimulator lidar(world, *caster, info, LidarModelConfig::ideal(), 1);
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

// Planes x = const facing the sensor at the origin (100 m square), with a material each.
struct Plane {
  double x = 5.0;
  double y_max = 50.0;  // the plane covers y in [−50, y_max]
  Material material{"white", TextureKind::plain, 0.8, 0.8, false};
};

World planes_world(const std::vector<Plane>& planes) {
  World w;
  w.name = "planes";
  for (const Plane& p : planes) {
    w.materials.push_back(p.material);
    const double L = 50.0;
    add_polygon(w, {{p.x, -L, -L}, {p.x, -L, L}, {p.x, p.y_max, L}, {p.x, p.y_max, -L}},
                static_cast<int>(w.materials.size() - 1));
  }
  return w;
}

struct LidarPlanes : ::testing::Test {
  io::LidarInfo info = default_sensor_suite().lidar;
  // Points of `scans` sweeps from the origin (sensor axes = world axes).
  std::vector<LidarPoint> sweep(const World& world, const LidarModelConfig& config, int scans = 1,
                                const People* people = nullptr, Time t0 = 0.0) const {
    const auto caster = make_ray_caster(world);
    LidarSimulator lidar(world, *caster, info, config, 7, people);
    std::vector<LidarPoint> out;
    for (int k = 0; k < scans; ++k) {
      const LidarScan s = lidar.scan(t0 + 0.1 * k, [](Time) { return SE3(); });
      out.insert(out.end(), s.points.begin(), s.points.end());
    }
    return out;
  }
};

Eigen::Vector3d position(const LidarPoint& p) { return {p.x, p.y, p.z}; }

TEST_F(LidarPlanes, RangeNoiseGrowsWithRangeAndIncidenceAsConfigured) {
  LidarModelConfig config = LidarModelConfig::ideal();
  config.range_noise.enabled = true;
  for (const double distance : {5.0, 15.0}) {
    const World world = planes_world({Plane{distance}});
    const auto caster = make_ray_caster(world);
    LidarSimulator lidar(world, *caster, info, config, 3);
    // Near normal incidence (cos θ > 0.98) and at 60° (cos θ in [0.48, 0.52]).
    for (const auto& [lo, hi] : {std::pair{0.98, 1.0}, std::pair{0.48, 0.52}}) {
      double sum2 = 0.0, predicted2 = 0.0;
      int n = 0;
      for (int k = 0; k < 4; ++k) {
        for (const LidarPoint& p : lidar.scan(0.1 * k, [](Time) { return SE3(); }).points) {
          const Eigen::Vector3d d = position(p).normalized();
          if (d.x() < lo || d.x() > hi) continue;
          const double truth = distance / d.x();
          sum2 += std::pow(position(p).norm() - truth, 2);
          predicted2 += std::pow(lidar.range_sigma(truth, d.x()), 2);
          ++n;
        }
      }
      ASSERT_GT(n, 300) << distance << " m, cos " << lo;
      const double sigma = std::sqrt(sum2 / n), expected = std::sqrt(predicted2 / n);
      EXPECT_NEAR(sigma, expected, 0.1 * expected) << distance << " m, cos θ in [" << lo << ", " << hi << "]";
      // The model's own figure: (σ0 + k R) / cos θ.
      const double mid = 0.5 * (lo + hi);
      EXPECT_NEAR(lidar.range_sigma(distance / mid, mid),
                  (info.range_noise_sigma + config.range_noise.per_metre * distance / mid) / mid, 1e-12);
    }
  }
  // Off: exact ranges.
  const World world = planes_world({Plane{5.0}});
  for (const LidarPoint& p : sweep(world, LidarModelConfig::ideal()))
    EXPECT_NEAR(position(p).norm(), 5.0 / position(p).normalized().x(), 1e-4);
}

// A board at x = near_x covering y < edge in front of a wall at x = far_x: the points within 60° of
// the x axis (away from the planes' far borders) that lie on neither.
int mixed_points(const std::vector<LidarPoint>& points, double near_x, double far_x, double* worst_angle) {
  int mixed = 0;
  for (const LidarPoint& p : points) {
    const Eigen::Vector3d d = position(p).normalized();
    const double r = position(p).norm();
    if (d.x() < 0.5) continue;
    if (std::abs(r - near_x / d.x()) < 0.01 || std::abs(r - far_x / d.x()) < 0.01) continue;
    ++mixed;
    EXPECT_GT(r, near_x / d.x());  // between the two surfaces
    EXPECT_LT(r, far_x / d.x());
    if (worst_angle) *worst_angle = std::max(*worst_angle, std::abs(std::atan2(d.y(), d.x()) - 0.001));
  }
  return mixed;
}

TEST_F(LidarPlanes, MixedPointsAppearAtADepthEdgeOnlyWithDivergence) {
  // The edge 1 mrad off the column at azimuth 90° (x axis): inside a 3 mrad footprint, outside a
  // 1 mrad one.
  const double edge = 5.6 * std::tan(0.001);
  const World world = planes_world({Plane{5.6, edge}, Plane{6.0}});
  LidarModelConfig config = LidarModelConfig::ideal();
  EXPECT_EQ(mixed_points(sweep(world, config), 5.6, 6.0, nullptr), 0);
  config.divergence.enabled = true;
  double worst = 0.0;
  const int mixed = mixed_points(sweep(world, config), 5.6, 6.0, &worst);
  EXPECT_GE(mixed, 8);  // most of the 16 beams of the column nearest the edge
  // Only beams whose footprint (0.7 of its half-width sampled) reaches the edge.
  EXPECT_LT(worst, 0.7 * 0.5e-3 * config.divergence.horizontal_mrad + 1e-4);
  config.divergence.horizontal_mrad = 1.0;
  EXPECT_EQ(mixed_points(sweep(world, config), 5.6, 6.0, nullptr), 0);
  // Surfaces farther apart than the merge distance give separate echoes: the strongest is kept.
  config.divergence.horizontal_mrad = 3.0;
  const World apart = planes_world({Plane{3.0, 3.0 * std::tan(0.001)}, Plane{6.0}});
  EXPECT_EQ(mixed_points(sweep(apart, config), 3.0, 6.0, nullptr), 0);
}

TEST_F(LidarPlanes, DropoutRateFallsWithReflectivityAsConfigured) {
  LidarModelConfig config = LidarModelConfig::ideal();
  config.detection.enabled = true;
  config.detection.reference_range = 8.0;  // so that dropouts are frequent at 5–20 m
  config.detection.reference_reflectivity = 0.8;
  const auto caster_world = planes_world({Plane{5.0}});
  const auto caster = make_ray_caster(caster_world);
  const LidarSimulator model(caster_world, *caster, info, config, 1);
  double previous_rate = 1.0;
  for (const double reflectivity : {0.8, 0.4, 0.2}) {
    const World world = planes_world({Plane{5.0, 50.0, Material{"m", TextureKind::plain, 0.5, reflectivity, false}}});
    const std::vector<LidarPoint> all = sweep(world, LidarModelConfig::ideal(), 4);
    double expected = 0.0;
    for (const LidarPoint& p : all) {
      const double cosine = position(p).normalized().x();
      expected += model.detection_probability(reflectivity, position(p).norm(), cosine);
    }
    const auto kept = static_cast<double>(sweep(world, config, 4).size());
    const double n = static_cast<double>(all.size());
    const double tolerance = 4.0 * std::sqrt(expected * (1.0 - expected / n)) + 1.0;
    EXPECT_NEAR(kept, expected, tolerance) << "reflectivity " << reflectivity;
    EXPECT_LT(kept / n, previous_rate) << "reflectivity " << reflectivity;
    previous_rate = kept / n;
  }
  EXPECT_LT(previous_rate, 0.9);  // the darkest plane loses returns
  // The threshold: detected half the time at the reference power.
  EXPECT_NEAR(model.detection_probability(0.8, 8.0, 1.0), 0.5, 1e-12);
}

TEST_F(LidarPlanes, BeamsPassThroughGlassAtTheConfiguredRate) {
  const World world =
      planes_world({Plane{3.0, 50.0, Material{"glass", TextureKind::plain, 0.3, 0.1, true}}, Plane{6.0}});
  LidarModelConfig config = LidarModelConfig::ideal();
  // Share of the returns from the pane among beams within 60° of its normal (those hit both).
  const auto on_pane = [](const std::vector<LidarPoint>& points) {
    double pane = 0, n = 0;
    for (const LidarPoint& p : points) {
      if (position(p).normalized().x() < 0.5) continue;
      pane += std::abs(p.x - 3.0F) < 0.01F ? 1 : 0;
      n += 1;
    }
    return pane / n;
  };
  EXPECT_EQ(on_pane(sweep(world, config)), 1.0);  // glass opaque when transmission is off
  config.glass_transmission = true;
  for (const double share : {0.1, 0.3}) {
    config.glass_return = share;
    const std::vector<LidarPoint> points = sweep(world, config, 2);
    const double n = 0.3 * static_cast<double>(points.size());  // fewer than those within 60°
    EXPECT_NEAR(on_pane(points), share, 4.0 * std::sqrt(share * (1 - share) / n)) << share;
  }
}

TEST(People, WalkDeterministicallyAtTheirSpeedClearOfObstacles) {
  const World world = load_world("office");
  PeopleConfig config;
  const People a(world, config, 5), b(world, config, 5), c(world, config, 6);
  ASSERT_EQ(a.positions(3.0).size(), 3U);
  EXPECT_EQ(a.positions(3.0), b.positions(3.0));
  EXPECT_NE(a.positions(3.0), c.positions(3.0));
  int walking = 0;
  for (int k = 0; k < 100; ++k) {
    const auto p0 = a.positions(0.5 * k), p1 = a.positions(0.5 * k + 0.1);
    for (std::size_t i = 0; i < p0.size(); ++i) {
      const double step = (p1[i] - p0[i]).norm();
      EXPECT_LE(step, config.speed * 0.1 + 1e-9);
      walking += std::abs(step - config.speed * 0.1) < 1e-9 ? 1 : 0;  // not turning round
    }
  }
  EXPECT_GT(walking, 250);
  config.enabled = false;
  EXPECT_TRUE(People(world, config, 5).positions(1.0).empty());
}

TEST_F(LidarPlanes, APersonIsSeenAtItsPositionAtTheTimeOfTheBeam) {
  // A room with walls far away, so that anything within 4 m is a person.
  World world = load_world("box_room");
  PeopleConfig config;
  config.count = 1;
  config.min_walk = 3.0;
  config.max_walk = 4.0;
  const People people(world, config, 9);
  const auto caster = make_ray_caster(world);
  LidarSimulator lidar(world, *caster, info, LidarModelConfig::ideal(), 1, &people);
  const SE3 pose(SO3(), Eigen::Vector3d(3.0, 2.0, 0.55));
  int seen = 0;
  for (int k = 0; k < 20; ++k) {
    const Time t0 = 0.37 * k;
    for (const LidarPoint& p : lidar.scan(t0, [&](Time) { return pose; }).points) {
      const Eigen::Vector3d w = pose * position(p);
      if (std::abs(box_distance(pose.translation(), (w - pose.translation()).normalized()) -
                   (w - pose.translation()).norm()) < 1e-3)
        continue;  // a wall, floor or ceiling
      ++seen;
      const Eigen::Vector2d axis = people.positions(t0 + p.time_offset)[0];
      EXPECT_NEAR((w.head<2>() - axis).norm(), config.radius, 1e-3);
      EXPECT_LE(w.z(), config.height + 1e-6);
    }
  }
  EXPECT_GT(seen, 100);
  // Without people (or with the switch off) only the room is seen.
  config.enabled = false;
  const People nobody(world, config, 9);
  LidarSimulator empty(world, *caster, info, LidarModelConfig::ideal(), 1, &nobody);
  for (const LidarPoint& p : empty.scan(0.0, [&](Time) { return pose; }).points) {
    const Eigen::Vector3d d = pose.rotation() * position(p).normalized();
    ASSERT_NEAR(position(p).norm(), box_distance(pose.translation(), d), 1e-4);
  }
}

}  // namespace
}  // namespace fednav::sim
