#include <fednav/cloud/filters.hpp>
#include <fednav/cloud/normals.hpp>
#include <fednav/cloud/polar.hpp>
#include <fednav/core/error.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace fednav::cloud {
namespace {

TEST(Polar, Eq1CorrectedAxes) {
  // α measured from +y towards +x; ω above the x-y plane.
  EXPECT_TRUE(polar_to_cartesian({2.0, 0.0, 0.0}).isApprox(Eigen::Vector3d(0, 2, 0)));
  EXPECT_TRUE(polar_to_cartesian({2.0, 0.0, std::numbers::pi / 2}).isApprox(Eigen::Vector3d(2, 0, 0)));
  EXPECT_TRUE(polar_to_cartesian({2.0, std::numbers::pi / 2, 0.3}).isApprox(Eigen::Vector3d(0, 0, 2), 1e-12));
}

TEST(Polar, RoundTrip) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> r(0.1, 100.0), w(-1.5, 1.5), a(-3.1, 3.1);
  for (int i = 0; i < 200; ++i) {
    const PolarPoint q{r(rng), w(rng), a(rng)};
    const PolarPoint back = cartesian_to_polar(polar_to_cartesian(q));
    EXPECT_NEAR(back.range, q.range, 1e-9);
    EXPECT_NEAR(back.elevation, q.elevation, 1e-9);
    EXPECT_NEAR(back.azimuth, q.azimuth, 1e-9);
  }
  const PolarPoint origin = cartesian_to_polar(Eigen::Vector3d::Zero());
  EXPECT_EQ(origin.range, 0.0);
}

TEST(Normals, PlaneFacesViewpointAndCurvatureSeparatesPlaneFromCorner) {
  PointCloud c;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) c.points.emplace_back(i * 0.1, j * 0.1, 2.0);  // plane z = 2
  const KdTree tree(c.points);
  const Normals n = estimate_normals(c, tree, NormalConfig{});
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_NEAR(n.normals[i].z(), -1.0, 1e-9);  // faces the origin below the plane
    EXPECT_LT(n.curvature[i], 1e-9);
  }
  const auto up = estimate_normals(c, tree, 8, Eigen::Vector3d(0, 0, 10));
  EXPECT_NEAR(up[100].z(), 1.0, 1e-9);

  PointCloud blob;
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 200; ++i) blob.points.emplace_back(g(rng), g(rng), g(rng));
  const KdTree blob_tree(blob.points);
  const Normals nb = estimate_normals(blob, blob_tree, NormalConfig{20, 0.0, {}});
  double mean_curvature = 0;
  for (double v : nb.curvature) mean_curvature += v / 200.0;
  EXPECT_GT(mean_curvature, 0.05);
}

TEST(Normals, TooFewPointsGiveZeroNormalAndSizeMismatchThrows) {
  PointCloud c;
  c.points = {{1, 0, 0}, {0, 1, 0}};
  const KdTree tree(c.points);
  const Normals n = estimate_normals(c, tree);
  EXPECT_EQ(n.normals[0], Eigen::Vector3d::Zero());
  const KdTree other(std::vector<Eigen::Vector3d>{{0, 0, 0}});
  EXPECT_THROW((void)estimate_normals(c, other), Error);
}

TEST(Filters, RangeBoxFinite) {
  PointCloud c;
  c.points = {{0.5, 0, 0}, {2, 0, 0}, {50, 0, 0}, {std::nan(""), 0, 0}};
  c.intensities = {1, 2, 3, 4};
  const PointCloud r = range_filter(c, 1.0, 10.0);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r.intensities[0], 2.f);
  EXPECT_THROW((void)range_filter(c, 5.0, 1.0), Error);
  EXPECT_EQ(remove_non_finite(c).size(), 3u);
  const Eigen::AlignedBox3d box(Eigen::Vector3d(0, -1, -1), Eigen::Vector3d(3, 1, 1));
  EXPECT_EQ(box_filter(c, box).size(), 2u);
  EXPECT_EQ(box_filter(c, box, false).size(), 1u);
}

TEST(Filters, StatisticalOutlierRemovesIsolatedPoints) {
  PointCloud c;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 500; ++i) c.points.emplace_back(u(rng), u(rng), u(rng));
  c.points.emplace_back(20, 20, 20);
  c.points.emplace_back(-30, 0, 0);
  const auto inliers = statistical_inliers(c);
  EXPECT_GE(inliers.size(), 480u);
  for (std::size_t i : inliers) EXPECT_LT(i, 500u);
}

}  // namespace
}  // namespace fednav::cloud
