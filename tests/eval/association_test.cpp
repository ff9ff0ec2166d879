#include <fednav/core/error.hpp>
#include <fednav/eval/association.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace fednav::eval {
namespace {

using ::testing::HasSubstr;

/// Poses at the given times; the x coordinate of each pose is its index, so a pair tells which
/// poses were matched.
std::vector<TimedPose> at_times(const std::vector<double>& times) {
  std::vector<TimedPose> poses(times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    poses[i].time = times[i];
    poses[i].T_world_body.translation().x() = static_cast<double>(i);
  }
  return poses;
}

std::string error_of(const std::vector<TimedPose>& ref, const std::vector<TimedPose>& est, double max_dt = 0.01) {
  try {
    (void)associate_by_time(ref, est, {max_dt});
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Association, PicksNearestWithinMaxDt) {
  const auto ref = at_times({0.0, 0.1, 0.2, 0.3, 0.4, 0.5});
  // 0.104 -> 0.1; 0.196 -> 0.2; 0.35 is 0.05 from both neighbours: rejected; 0.4 exact.
  const auto est = at_times({0.104, 0.196, 0.35, 0.4});
  const PosePairs pairs = associate_by_time(ref, est, {0.01});
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs.ref_index, (std::vector<std::size_t>{1, 2, 4}));
  EXPECT_EQ(pairs.est_index, (std::vector<std::size_t>{0, 1, 3}));
  EXPECT_DOUBLE_EQ(pairs.times[1], 0.196);
  EXPECT_DOUBLE_EQ(pairs.ref[1].translation().x(), 2.0);
  EXPECT_DOUBLE_EQ(pairs.est[1].translation().x(), 1.0);
}

TEST(Association, MaxDtIsInclusiveAndTiesTakeTheEarlierPose) {
  const auto ref = at_times({0.0, 0.5, 1.0, 1.5});
  const auto est = at_times({0.25, 1.0});  // 0.25 is 0.25 from 0.0 and 0.5
  const PosePairs pairs = associate_by_time(ref, est, {0.25});
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs.ref_index[0], 0u);
  EXPECT_EQ(pairs.ref_index[1], 2u);
}

TEST(Association, IteratesOverTheShorterTrajectoryAsEvo) {
  // The reference is the shorter here: each reference pose takes its nearest estimate, so one
  // estimate pose may serve two reference poses.
  const auto ref = at_times({1.0, 1.004});
  const auto est = at_times({0.0, 0.5, 1.002, 2.0});
  const PosePairs pairs = associate_by_time(ref, est, {0.01});
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs.est_index, (std::vector<std::size_t>{2, 2}));
  EXPECT_EQ(pairs.ref_index, (std::vector<std::size_t>{0, 1}));
}

TEST(Association, RepeatedTimestampsMatchTheFirstOfThem) {
  const auto ref = at_times({0.0, 0.1, 0.1, 0.2});
  const auto est = at_times({0.1, 0.1});
  const PosePairs pairs = associate_by_time(ref, est);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs.ref_index, (std::vector<std::size_t>{1, 1}));
  EXPECT_EQ(pairs.est_index, (std::vector<std::size_t>{0, 1}));
}

TEST(Association, AgreesWithBruteForceArgmin) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(0.001, 0.02);
  std::vector<double> ref_t;
  std::vector<double> est_t;
  for (double t = 0.0; ref_t.size() < 3000; t += step(rng)) ref_t.push_back(t);
  for (double t = 0.003; est_t.size() < 500; t += 5.0 * step(rng)) est_t.push_back(t);
  const auto ref = at_times(ref_t);
  const auto est = at_times(est_t);
  const PosePairs pairs = associate_by_time(ref, est, {0.004});
  std::size_t k = 0;
  for (std::size_t i = 0; i < est_t.size(); ++i) {
    std::size_t best = 0;
    for (std::size_t j = 1; j < ref_t.size(); ++j) {
      if (std::abs(ref_t[j] - est_t[i]) < std::abs(ref_t[best] - est_t[i])) best = j;
    }
    if (std::abs(ref_t[best] - est_t[i]) > 0.004) continue;
    ASSERT_LT(k, pairs.size());
    EXPECT_EQ(pairs.est_index[k], i);
    EXPECT_EQ(pairs.ref_index[k], best);
    ++k;
  }
  EXPECT_EQ(k, pairs.size());
  EXPECT_GT(k, 100u);
}

TEST(Association, NoOverlapAndBadInputAreErrors) {
  EXPECT_THAT(error_of(at_times({0.0, 1.0}), at_times({5.0, 6.0})), HasSubstr("no overlapping timestamps"));
  EXPECT_THAT(error_of(at_times({0.0, 1.0}), at_times({5.0, 6.0})), HasSubstr("estimate [5.0"));
  EXPECT_THAT(error_of({}, at_times({0.0})), HasSubstr("reference has no poses"));
  EXPECT_THAT(error_of(at_times({0.0, 1.0}), at_times({0.5, 0.4})), HasSubstr("time goes back at pose 1"));
  EXPECT_THAT(error_of(at_times({0.0}), at_times({0.0}), 0.0), HasSubstr("max_dt must be positive"));
}

TEST(Association, ByIndexNeedsEqualCounts) {
  const PosePairs pairs = associate_by_index(at_times({0, 1, 2}), at_times({0, 1, 2}));
  EXPECT_EQ(pairs.size(), 3u);
  EXPECT_DOUBLE_EQ(pairs.est[2].translation().x(), 2.0);
  try {
    (void)associate_by_index(at_times({0, 1, 2}), at_times({0, 1}));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("the reference has 3 poses, the estimate 2"));
  }
}

}  // namespace
}  // namespace fednav::eval
