#include "features/surface_heading.hpp"

#include <fednav/io/cloud_io.hpp>

#include "support/test_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace fednav::features::detail {
namespace {

constexpr double degree = std::numbers::pi / 180.0;

/// Signed difference of two headings modulo a quarter turn, degrees in [−45, 45].
double quarter_turn_difference(double a, double b) { return std::remainder(a - b, std::numbers::pi / 2.0) / degree; }

/// A 10 m x 6 m room (floor, four walls, a cabinet) with its walls at `heading`, sampled at random.
cloud::PointCloud room(double heading, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  cloud::PointCloud c;
  const auto add = [&](double x, double y, double z) {
    c.points.emplace_back(x + noise(rng), y + noise(rng), z + noise(rng));
  };
  for (int i = 0; i < 8000; ++i) add(-5 + 10 * u(rng), -3 + 6 * u(rng), 0.0);
  for (int i = 0; i < 3000; ++i) {
    add(-5 + 10 * u(rng), -3.0, 3 * u(rng));
    add(-5 + 10 * u(rng), 3.0, 3 * u(rng));
    add(-5.0, -3 + 6 * u(rng), 3 * u(rng));
    add(5.0, -3 + 6 * u(rng), 3 * u(rng));
  }
  for (int i = 0; i < 800; ++i) add(1.0 + 0.5 * u(rng), 2.4, 2 * u(rng));  // cabinet front
  const Eigen::Matrix3d R = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (auto& p : c.points) p = R * p;
  return c;
}

TEST(SurfaceHeading, FindsTheWallsHeadingModuloAQuarterTurn) {
  for (double heading_deg : {0.0, 17.0, 44.0, 46.0, 71.0, 133.0, -20.0}) {
    const double found = dominant_surface_heading(room(heading_deg * degree, 1), 0.5);
    EXPECT_GE(found, 0.0);
    EXPECT_LT(found, std::numbers::pi / 2.0);
    EXPECT_NEAR(quarter_turn_difference(found, heading_deg * degree), 0.0, 0.5) << "walls at " << heading_deg << "°";
  }
}

TEST(SurfaceHeading, FollowsARealScanAsItTurns) {
  FEDNAV_REQUIRE_SHARED_DATA("lidar/sad_16line_ring/first.pcd");
  const cloud::PointCloud a = io::read_cloud(test::shared_data("lidar/sad_16line_ring/first.pcd"));
  const double h0 = dominant_surface_heading(a, 0.5);
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (double turn_deg : {10.0, 30.0, 45.0, 80.0}) {
    const SE3 T(SO3::rot_z(turn_deg * degree), Eigen::Vector3d(1.0, 0.0, 0.0));
    cloud::PointCloud b = cloud::transformed(a, T);
    for (auto& p : b.points) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    EXPECT_NEAR(quarter_turn_difference(dominant_surface_heading(b, 0.5), h0 + turn_deg * degree), 0.0, 2.5)
        << "turned " << turn_deg << "°";
  }
}

TEST(SurfaceHeading, PointsThousandsOfKilometresAwayAreLeftOut) {
  cloud::PointCloud c = room(25.0 * degree, 4);
  c.points.emplace_back(1e30, -1e30, 0.0);  // a corrupt range: no cell index for it
  c.points.emplace_back(-3e6, 2e6, 1.0);
  EXPECT_NEAR(quarter_turn_difference(dominant_surface_heading(c, 0.5), 25.0 * degree), 0.0, 0.5);
}

TEST(SurfaceHeading, IsZeroWithoutVerticalSurfaces) {
  cloud::PointCloud floor;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int i = 0; i < 5000; ++i) floor.points.emplace_back(u(rng), u(rng), 0.0);
  EXPECT_EQ(dominant_surface_heading(floor, 0.5), 0.0);
  EXPECT_EQ(dominant_surface_heading(cloud::PointCloud{}, 0.5), 0.0);
  cloud::PointCloud nan;
  nan.points.assign(10, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(dominant_surface_heading(nan, 0.5), 0.0);
}

}  // namespace
}  // namespace fednav::features::detail
