#include <fednav/core/error.hpp>
#include <fednav/features/iss.hpp>
#include <fednav/features/quality.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

namespace fednav::features {
namespace {

/// Points on the surface of a 2 m cube: ISS keypoints belong at its corners.
cloud::PointCloud cube_surface() {
  cloud::PointCloud c;
  const int n = 21;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double a = -1.0 + 2.0 * i / (n - 1), b = -1.0 + 2.0 * j / (n - 1);
      for (double s : {-1.0, 1.0}) {
        c.points.emplace_back(s, a, b);
        c.points.emplace_back(a, s, b);
        c.points.emplace_back(a, b, s);
      }
    }
  return c;
}

TEST(Iss, KeypointsOfACubeLieOnItsEdgesNotOnItsFaces) {
  const cloud::PointCloud c = cube_surface();
  for (IssWeighting w : {IssWeighting::density, IssWeighting::inverse_distance, IssWeighting::none}) {
    IssConfig config;
    config.salient_radius = 0.35;
    config.non_max_radius = 0.3;
    config.weighting = w;
    const Keypoints k = detect_iss(c, config);
    ASSERT_FALSE(k.empty());
    for (std::size_t i = 0; i < k.size(); ++i) {
      // Flat faces have λ3 = 0; only neighbourhoods that reach over an edge have three spread-out
      // eigenvalues: at least two coordinates near ±1.
      Eigen::Vector3d a = k.points[i].cwiseAbs();
      std::sort(a.data(), a.data() + 3);
      EXPECT_GT(a[1], 0.6) << k.points[i].transpose();
      EXPECT_EQ(k.points[i], c.points[k.source_index[i]]);
      EXPECT_GT(k.response[i], 0.f);
    }
  }
}

TEST(Iss, DegenerateInputAndBadConfiguration) {
  EXPECT_TRUE(detect_iss(cloud::PointCloud{}).empty());
  cloud::PointCloud one;
  one.points = {{0, 0, 0}};
  EXPECT_TRUE(detect_iss(one).empty());
  cloud::PointCloud nan;
  nan.points.assign(10, Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(detect_iss(nan).empty());
  cloud::PointCloud same;
  same.points.assign(10, Eigen::Vector3d::Ones());
  EXPECT_TRUE(detect_iss(same).empty());
  IssConfig bad;
  bad.gamma_21 = 0.0;
  EXPECT_THROW((void)detect_iss(cube_surface(), bad), Error);
  bad = IssConfig{};
  bad.min_neighbors = 0;
  EXPECT_THROW((void)detect_iss(cube_surface(), bad), Error);
}

TEST(Quality, RepeatabilityAndChanceCorrection) {
  cloud::PointCloud c;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int i = 0; i < 5000; ++i) c.points.emplace_back(u(rng), u(rng), 0.1 * u(rng));
  const SE3 T(SO3::rot_z(0.5), Eigen::Vector3d(1, 2, 0));
  const cloud::PointCloud moved = cloud::transformed(c, T);
  Keypoints a, b;
  for (int i = 0; i < 50; ++i) {
    a.points.push_back(c.points[static_cast<std::size_t>(i * 7)]);
    b.points.push_back(moved.points[static_cast<std::size_t>(i * 7)]);
  }
  const Repeatability perfect = repeatability(a, b, T, c, moved);
  EXPECT_EQ(perfect.counted, 50u);
  EXPECT_DOUBLE_EQ(perfect.raw, 1.0);
  EXPECT_LT(perfect.chance, 0.2);
  EXPECT_NEAR(perfect.corrected, 1.0, 1e-12);
  // Keypoints unrelated to each other repeat only by chance: corrected near 0.
  Keypoints shuffled;
  for (int i = 0; i < 50; ++i) shuffled.points.push_back(moved.points[static_cast<std::size_t>(4000 + i * 13)]);
  EXPECT_LT(repeatability(a, shuffled, T, c, moved).corrected, 0.2);

  // Descriptor distinctiveness: equal descriptors at corresponding keypoints match perfectly.
  a.descriptors = Descriptors::Random(50, 16);
  b.descriptors = a.descriptors;
  const MatchPrecision m = match_precision(a, b, T);
  EXPECT_EQ(m.matches, 50u);
  EXPECT_DOUBLE_EQ(m.precision, 1.0);
  b.descriptors = Descriptors::Random(50, 8);
  EXPECT_THROW((void)match_precision(a, b, T), Error);
}

}  // namespace
}  // namespace fednav::features
