#include <fednav/core/error.hpp>
#include <fednav/core/so3.hpp>
#include <fednav/eval/alignment.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace fednav::eval {
namespace {

using ::testing::HasSubstr;

std::vector<Eigen::Vector3d> random_points(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::vector<Eigen::Vector3d> points(n);
  for (auto& p : points) p = {u(rng), u(rng), u(rng)};
  return points;
}

struct KnownSim3 {
  Eigen::Matrix3d R = SO3::exp(Eigen::Vector3d(0.3, -1.2, 2.0)).matrix();
  Eigen::Vector3d t{4.0, -2.0, 0.5};
  double scale = 2.5;
  [[nodiscard]] Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * (R * p) + t; }
};

TEST(Umeyama, RecoversAKnownSim3) {
  const KnownSim3 truth;
  const auto est = random_points(50, 1);
  std::vector<Eigen::Vector3d> ref;
  for (const auto& p : est) ref.push_back(truth.apply(p));
  const AlignmentResult a = umeyama(est, ref, true);
  EXPECT_NEAR(a.scale, truth.scale, 1e-12);
  EXPECT_TRUE(a.T_ref_est.linear().isApprox(truth.R, 1e-12));
  EXPECT_TRUE(a.T_ref_est.translation().isApprox(truth.t, 1e-12));
  EXPECT_EQ(a.count, 50u);
}

TEST(Umeyama, RecoversAKnownSe3AndIgnoresScaleWithoutSim3) {
  KnownSim3 truth;
  truth.scale = 1.0;
  const auto est = random_points(20, 2);
  std::vector<Eigen::Vector3d> ref;
  for (const auto& p : est) ref.push_back(truth.apply(p));
  const AlignmentResult a = umeyama(est, ref, false);
  EXPECT_DOUBLE_EQ(a.scale, 1.0);
  EXPECT_TRUE(a.T_ref_est.linear().isApprox(truth.R, 1e-12));
  EXPECT_TRUE(a.T_ref_est.translation().isApprox(truth.t, 1e-12));
}

TEST(Umeyama, PlanarPointsAreEnoughAndMirrorImagesGiveARotation) {
  // All points in the plane z = 0 (rank 2): the rotation is still determined.
  std::vector<Eigen::Vector3d> est = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {3, 1, 0}};
  KnownSim3 truth;
  truth.scale = 1.0;
  std::vector<Eigen::Vector3d> ref;
  for (const auto& p : est) ref.push_back(truth.apply(p));
  const AlignmentResult a = umeyama(est, ref, false);
  EXPECT_TRUE(a.T_ref_est.linear().isApprox(truth.R, 1e-12));
  // A mirrored copy cannot be matched by a rotation: the result is still a proper rotation.
  std::vector<Eigen::Vector3d> mirrored;
  for (const auto& p : random_points(10, 3)) mirrored.push_back({-p.x(), p.y(), p.z()});
  const AlignmentResult m = umeyama(random_points(10, 3), mirrored, false);
  EXPECT_NEAR(m.T_ref_est.linear().determinant(), 1.0, 1e-12);
}

std::string error_of(const std::vector<Eigen::Vector3d>& est, const std::vector<Eigen::Vector3d>& ref) {
  try {
    (void)umeyama(est, ref, true);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Umeyama, DegenerateInputIsAnError) {
  EXPECT_THAT(error_of({{0, 0, 0}, {1, 1, 1}}, {{0, 0, 0}, {1, 1, 1}}), HasSubstr("at least 3 matched poses, got 2"));
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 2, 3}, {2, 4, 6}, {-1, -2, -3}};
  const std::vector<Eigen::Vector3d> other = {{5, 0, 0}, {6, 0, 1}, {7, 1, 0}, {4, 2, 2}};
  EXPECT_THAT(error_of(line, other), HasSubstr("collinear"));
  EXPECT_THAT(error_of(other, line), HasSubstr("collinear"));
  const std::vector<Eigen::Vector3d> same(5, Eigen::Vector3d(1, 2, 3));
  EXPECT_THAT(error_of(same, std::vector<Eigen::Vector3d>(5, Eigen::Vector3d::Zero())), HasSubstr("degenerate"));
}

TEST(Align, AppliesScaleThenTransformToEveryEstimatedPose) {
  const KnownSim3 truth;
  PosePairs pairs;
  const auto points = random_points(10, 4);
  for (std::size_t i = 0; i < points.size(); ++i) {
    Eigen::Isometry3d est = Eigen::Isometry3d::Identity();
    est.linear() = SO3::exp(Eigen::Vector3d(0.1 * static_cast<double>(i), 0.0, 0.2)).matrix();
    est.translation() = points[i];
    Eigen::Isometry3d ref = Eigen::Isometry3d::Identity();
    ref.linear() = truth.R * est.linear();
    ref.translation() = truth.apply(points[i]);
    pairs.est.push_back(est);
    pairs.ref.push_back(ref);
  }
  const AlignmentResult a = align(pairs, Alignment::sim3);
  EXPECT_NEAR(a.scale, truth.scale, 1e-12);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_TRUE(pairs.est[i].matrix().isApprox(pairs.ref[i].matrix(), 1e-12)) << i;
  }
  // none leaves the poses alone.
  PosePairs copy = pairs;
  const AlignmentResult none = align(copy, Alignment::none);
  EXPECT_EQ(none.count, 0u);
  EXPECT_TRUE(copy.est[3].matrix() == pairs.est[3].matrix());
}

TEST(Align, ParsesItsNames) {
  EXPECT_EQ(parse_alignment("sim3"), Alignment::sim3);
  EXPECT_EQ(to_string(parse_alignment("se3")), "se3");
  EXPECT_THROW((void)parse_alignment("SE3"), Error);
}

}  // namespace
}  // namespace fednav::eval
