#include <fednav/core/error.hpp>
#include <fednav/core/so3.hpp>
#include <fednav/eval/evaluate.hpp>
#include <fednav/eval/rpe.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace fednav::eval {
namespace {

using ::testing::HasSubstr;

Eigen::Isometry3d pose(double x, double y, double yaw = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = SO3::rot_z(yaw).matrix();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  return T;
}

TEST(Rpe, EqualsHandComputation) {
  PosePairs pairs;
  pairs.ref = {pose(0, 0), pose(1, 0), pose(2, 0)};
  pairs.est = {pose(0, 0), pose(1.1, 0), pose(2.1, 0.2, 0.1)};
  // (0,1): Q_rel = P_rel up to 0.1 m along x. (1,2): P_1⁻¹ P_2 = [R_z(0.1), (1, 0.2, 0)], Q_rel = (1, 0, 0),
  // so E = [R_z(0.1), (0, 0.2, 0)].
  const RpeResult r = compute_rpe(pairs);
  ASSERT_EQ(r.pairs.size(), 2u);
  EXPECT_NEAR(r.translation_errors[0], 0.1, 1e-12);
  EXPECT_NEAR(r.translation_errors[1], 0.2, 1e-12);
  EXPECT_NEAR(r.rotation_errors_deg[0], 0.0, 1e-12);
  EXPECT_NEAR(r.rotation_errors_deg[1], 0.1 * 180.0 / std::numbers::pi, 1e-10);
  EXPECT_NEAR(r.translation.rmse, std::sqrt((0.01 + 0.04) / 2.0), 1e-12);
  EXPECT_NEAR(r.translation.mean, 0.15, 1e-12);
  EXPECT_EQ(r.translation.count, 2u);
}

TEST(Rpe, ErrorIsInTheReferenceIncrementFrame) {
  // A rotated start does not change E: both increments are compared in their own start frames.
  PosePairs pairs;
  const Eigen::Isometry3d start = pose(5, -3, 1.0);
  pairs.ref = {start, start * pose(1, 0)};
  pairs.est = {pose(0, 0), pose(1, 0.3)};
  const RpeResult r = compute_rpe(pairs);
  EXPECT_NEAR(r.translation_errors[0], 0.3, 1e-12);
}

PosePairs along_x(std::size_t n, double step) {
  PosePairs pairs;
  for (std::size_t i = 0; i < n; ++i) {
    pairs.ref.push_back(pose(step * static_cast<double>(i), 0));
    pairs.est.push_back(pose(step * static_cast<double>(i), 0));
  }
  return pairs;
}

TEST(Rpe, FramePairsAreConsecutiveStepsOfDelta) {
  const auto pairs = select_rpe_pairs(along_x(7, 0.4), {2.0, DeltaUnit::frames});
  EXPECT_EQ(pairs, (std::vector<std::pair<std::size_t, std::size_t>>{{0, 2}, {2, 4}, {4, 6}}));
}

TEST(Rpe, DistancePairsFollowEvoFilterPairsByPath) {
  // Path 0.4 m per pose: the path reaches 1 m at poses 3 and 6 (evo starts counting at pose 0 but
  // takes the first index only when the path reaches delta).
  const auto pairs = select_rpe_pairs(along_x(7, 0.4), {1.0, DeltaUnit::metres});
  EXPECT_EQ(pairs, (std::vector<std::pair<std::size_t, std::size_t>>{{3, 6}}));
  // The path is the estimate's: a zig-zag estimate travels farther than its chord.
  PosePairs zigzag = along_x(5, 1.0);
  for (std::size_t i = 0; i < zigzag.size(); ++i) zigzag.est[i] = pose(static_cast<double>(i), i % 2 == 0 ? 0.0 : 1.0);
  const auto zig_pairs = select_rpe_pairs(zigzag, {1.4, DeltaUnit::metres});
  EXPECT_EQ(zig_pairs, (std::vector<std::pair<std::size_t, std::size_t>>{{1, 2}, {2, 3}, {3, 4}}));
}

std::string error_of(const PosePairs& pairs, const RpeConfig& config) {
  try {
    (void)select_rpe_pairs(pairs, config);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Rpe, BadDeltaIsAnError) {
  EXPECT_THAT(error_of(along_x(5, 1.0), {1.5, DeltaUnit::frames}), HasSubstr("positive integer"));
  EXPECT_THAT(error_of(along_x(5, 1.0), {0.0, DeltaUnit::frames}), HasSubstr("positive integer"));
  EXPECT_THAT(error_of(along_x(5, 1.0), {-1.0, DeltaUnit::metres}), HasSubstr("must be positive"));
  EXPECT_THAT(error_of(along_x(5, 1.0), {5.0, DeltaUnit::frames}), HasSubstr("gives no pose pair"));
  EXPECT_THAT(error_of(along_x(5, 1.0), {100.0, DeltaUnit::metres}), HasSubstr("use a smaller delta"));
  EXPECT_EQ(parse_delta_unit("m"), DeltaUnit::metres);
  EXPECT_THROW((void)parse_delta_unit("s"), Error);
}

/// A curved 3D reference and an estimate that is the reference seen through a Sim(3).
std::pair<Trajectory, Trajectory> sim3_pair(double scale) {
  Trajectory ref;
  Trajectory est;
  const SE3 T_est_ref(SO3::exp(Eigen::Vector3d(0.2, 0.1, 1.0)), Eigen::Vector3d(3, 1, -2));
  for (int i = 0; i < 100; ++i) {
    const double t = 0.1 * i;
    const SE3 T(SO3::rot_z(0.3 * t) * SO3::rot_x(0.1 * std::sin(t)),
                Eigen::Vector3d(std::cos(t), std::sin(t), 0.1 * t));
    ref.push_back(t, T);
    SE3 E = T_est_ref * T;
    E.translation() = scale * E.translation();
    est.push_back(t + 0.001, E);
  }
  return {ref, est};
}

TEST(Evaluate, AlignmentAppliesToBothAteAndRpe) {
  const auto [ref, est] = sim3_pair(0.5);
  EvaluationConfig config;
  config.alignment = Alignment::sim3;
  const EvaluationResult aligned = evaluate(ref, est, config);
  EXPECT_EQ(aligned.matched, 100u);
  EXPECT_NEAR(aligned.alignment.scale, 2.0, 1e-9);
  EXPECT_LT(aligned.ate.translation.max, 1e-9);
  EXPECT_LT(aligned.rpe.translation.max, 1e-9);
  EXPECT_LT(aligned.rpe.rotation_deg.max, 1e-6);
  // Without alignment the halved scale shows in the RPE (rotation is unaffected by scale).
  config.alignment = Alignment::none;
  const EvaluationResult raw = evaluate(ref, est, config);
  EXPECT_GT(raw.rpe.translation.mean, 0.01);
  EXPECT_LT(raw.rpe.rotation_deg.max, 1e-6);
  // SE(3) cannot undo the scale.
  config.alignment = Alignment::se3;
  EXPECT_GT(evaluate(ref, est, config).ate.translation.rmse, 0.1);
}

TEST(Evaluate, HorizontalErrorIgnoresHeight) {
  Trajectory ref;
  Trajectory est;
  for (int i = 0; i < 10; ++i) {
    ref.push_back(i, SE3(SO3(), Eigen::Vector3d(i, 0, 0)));
    est.push_back(i, SE3(SO3(), Eigen::Vector3d(i, 0.3, 0.4)));
  }
  const EvaluationResult r = evaluate(ref, est);
  EXPECT_NEAR(r.ate.translation.mean, 0.5, 1e-12);
  EXPECT_NEAR(r.ate.horizontal.mean, 0.3, 1e-12);
  EXPECT_NEAR(r.ate.horizontal.p95, 0.3, 1e-12);
}

TEST(Evaluate, CollinearTrajectoryCannotBeAligned) {
  Trajectory ref;
  for (int i = 0; i < 10; ++i) ref.push_back(i, SE3(SO3(), Eigen::Vector3d(i, 2.0 * i, 0)));
  EvaluationConfig config;
  config.alignment = Alignment::se3;
  try {
    (void)evaluate(ref, ref, config);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("collinear"));
  }
  config.alignment = Alignment::none;
  EXPECT_NEAR(evaluate(ref, ref, config).ate.translation.max, 0.0, 1e-15);
}

}  // namespace
}  // namespace fednav::eval
