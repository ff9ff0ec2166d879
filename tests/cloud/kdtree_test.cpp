#include <fednav/cloud/kdtree.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace fednav::cloud {
namespace {

std::vector<Eigen::Vector3d> random_points(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::vector<Eigen::Vector3d> pts(n);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  return pts;
}

std::vector<Neighbor> brute_force(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& q) {
  std::vector<Neighbor> all;
  for (std::size_t i = 0; i < pts.size(); ++i) all.push_back({i, (pts[i] - q).squaredNorm()});
  std::sort(all.begin(), all.end(),
            [](const Neighbor& a, const Neighbor& b) { return a.squared_distance < b.squared_distance; });
  return all;
}

TEST(KdTree, MatchesBruteForce) {
  const auto pts = random_points(2000, 1);
  const KdTree tree(pts);
  const auto queries = random_points(50, 2);
  std::vector<Neighbor> knn, in_radius;
  for (const auto& q : queries) {
    const auto expected = brute_force(pts, q);
    const auto nearest = tree.nearest(q);
    ASSERT_TRUE(nearest.has_value());
    EXPECT_EQ(nearest->index, expected[0].index);
    EXPECT_DOUBLE_EQ(nearest->squared_distance, expected[0].squared_distance);

    tree.knn(q, 7, knn);
    ASSERT_EQ(knn.size(), 7u);
    for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(knn[i].index, expected[i].index);

    tree.radius(q, 2.5, in_radius);
    const auto count = static_cast<std::size_t>(std::count_if(
        expected.begin(), expected.end(), [](const Neighbor& n) { return n.squared_distance <= 2.5 * 2.5; }));
    ASSERT_EQ(in_radius.size(), count);
    for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(in_radius[i].index, expected[i].index);
  }
}

TEST(KdTree, EmptyAndTinyInputs) {
  const KdTree empty(std::vector<Eigen::Vector3d>{});
  std::vector<Neighbor> out{{1, 1.0}};
  EXPECT_FALSE(empty.nearest(Eigen::Vector3d::Zero()).has_value());
  empty.knn(Eigen::Vector3d::Zero(), 3, out);
  EXPECT_TRUE(out.empty());
  const KdTree one({Eigen::Vector3d(1, 2, 3)});
  one.knn(Eigen::Vector3d::Zero(), 5, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_DOUBLE_EQ(out[0].squared_distance, 14.0);
}

}  // namespace
}  // namespace fednav::cloud
