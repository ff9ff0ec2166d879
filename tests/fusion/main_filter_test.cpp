#include <fednav/core/error.hpp>
#include <fednav/fusion/health_monitor.hpp>
#include <fednav/fusion/main_filter.hpp>

#include <gtest/gtest.h>

namespace fednav::fusion {
namespace {

using enum SubFilterKind;

LocalEstimate scalar(SubFilterKind id, double x, double var, double ratio = 1.0) {
  return {id, Eigen::VectorXd::Constant(1, x), Eigen::MatrixXd::Constant(1, 1, var), ratio};
}

TEST(MainFilter, ModesAreSelectedByName) {
  for (MainFilterMode mode : all_main_filter_modes()) EXPECT_EQ(parse_main_filter_mode(to_string(mode)), mode);
  EXPECT_THROW((void)parse_main_filter_mode("kalman"), Error);
  EXPECT_THROW((void)make_main_filter(MainFilterMode::kCentralized, {}), Error);
  EXPECT_THROW((void)make_main_filter(MainFilterMode::kClassic, MainFilterConfig{1.5}), Error);
}

TEST(MainFilter, ClassicFusesByInformationWithFixedBeta) {
  const auto f = make_main_filter(MainFilterMode::kClassic, MainFilterConfig{0.4});
  const FusedEstimate out = f->fuse({scalar(kLidar, 1.0, 1.0), scalar(kVisual, 3.0, 3.0)});
  EXPECT_NEAR(out.P(0, 0), 0.75, 1e-12);
  EXPECT_NEAR(out.x[0], 0.75 * (1.0 + 1.0), 1e-12);
  EXPECT_NEAR(out.beta[0], 0.4, 1e-12);
  EXPECT_NEAR(out.beta[1], 0.6, 1e-12);
  EXPECT_TRUE(out.reset);
  EXPECT_FALSE(
      make_main_filter(MainFilterMode::kClassicNoReset, {})->fuse({scalar(kLidar, 1, 1), scalar(kVisual, 1, 1)}).reset);
  // a single sub-filter passes through with β = 1
  const FusedEstimate one = f->fuse({scalar(kVisual, 2.0, 5.0)});
  EXPECT_EQ(one.x[0], 2.0);
  EXPECT_EQ(one.beta[0], 1.0);
}

TEST(MainFilter, AdaptiveDownWeightsAnInconsistentSubFilter) {
  const auto f = make_main_filter(MainFilterMode::kAdaptive, {});
  const FusedEstimate equal = f->fuse({scalar(kLidar, 0.0, 1.0), scalar(kVisual, 1.0, 1.0)});
  EXPECT_NEAR(equal.x[0], 0.5, 1e-12);
  EXPECT_NEAR(equal.beta[0], 0.5, 1e-12);
  const FusedEstimate skewed = f->fuse({scalar(kLidar, 0.0, 1.0, 4.0), scalar(kVisual, 1.0, 1.0)});
  EXPECT_NEAR(skewed.x[0], 0.8, 1e-12);  // weights 1/4 : 1
  EXPECT_NEAR(skewed.beta[0], 0.2, 1e-12);
  EXPECT_NEAR(skewed.beta[0] + skewed.beta[1], 1.0, 1e-12);
}

TEST(MainFilter, PaperWlsWeightsFollowEquation19AsPrinted) {
  // eq. 19 with X̂_i = X_INS − δx̂_i minimises |a δx̂₁ + b δx̂₂|: the sub-filter with the smaller
  // corrections gets the larger weight. With δx̂₁ = 2 u and δx̂₂ = −u every epoch, a δx̂₁ + b δx̂₂ = 0
  // at a = 1/3.
  MainFilterConfig config;
  config.min_beta = 0.0;
  const auto f = make_main_filter(MainFilterMode::kPaperWls, config);
  FusedEstimate out;
  for (int k = 0; k < 5; ++k) out = f->fuse({scalar(kLidar, 2.0, 1.0), scalar(kVisual, -1.0, 1.0)});
  EXPECT_NEAR(out.beta[0], 1.0 / 3.0, 1e-6);
  EXPECT_NEAR(out.x[0], 0.0, 1e-6);
  EXPECT_NEAR(out.P(0, 0), (1.0 / 9.0 + 4.0 / 9.0), 1e-6);
  // degenerate history (identical corrections): the weights stay finite and sum to one
  const auto g = make_main_filter(MainFilterMode::kPaperWls, {});
  const FusedEstimate d = g->fuse({scalar(kLidar, 0.0, 1.0), scalar(kVisual, 0.0, 1.0)});
  EXPECT_NEAR(d.beta[0] + d.beta[1], 1.0, 1e-12);
  EXPECT_TRUE(d.x.allFinite());
}

TEST(HealthMonitor, ExcludesOnLargeInnovationsAndReadmitsAfterConsistentOnes) {
  FaultDetectionConfig config;
  config.readmit_after = 3;
  HealthMonitor m(config);
  EXPECT_EQ(m.health(), Health::kNotStarted);
  for (int i = 0; i < 20; ++i) m.record(7.0, 7);  // mean NIS = dof: consistent
  EXPECT_TRUE(m.healthy());
  m.record(200.0, 7);
  EXPECT_EQ(m.health(), Health::kProbation);
  EXPECT_EQ(m.stats().exclusions, 1u);
  m.record(5.0, 7);
  m.record(60.0, 7);  // breaks the run of passes
  m.record(5.0, 7);
  m.record(5.0, 7);
  EXPECT_EQ(m.health(), Health::kProbation);
  m.record(5.0, 7);
  EXPECT_TRUE(m.healthy());
  EXPECT_EQ(m.stats().readmissions, 1u);
}

TEST(HealthMonitor, SensorFlagExcludesAndRecoveryGoesThroughProbation) {
  HealthMonitor m;
  m.record(1.0, 2);
  m.set_sensor_flag(false);
  EXPECT_EQ(m.health(), Health::kFlagged);
  m.record(1.0, 2);
  EXPECT_EQ(m.health(), Health::kFlagged);
  m.set_sensor_flag(true);
  EXPECT_EQ(m.health(), Health::kProbation);
  for (int i = 0; i < 5; ++i) m.record(1.0, 2);
  EXPECT_TRUE(m.healthy());
}

TEST(HealthMonitor, WindowedTestCatchesASmallPersistentBias) {
  // Each NIS (15 for dof 7) passes a single 0.9999 gate (29.9) but a window of them does not
  // (4 × 15 = 60 > χ²_0.999(28) = 56.9).
  HealthMonitor m;
  int excluded_after = -1;
  for (int i = 0; i < 10 && excluded_after < 0; ++i) {
    EXPECT_LT(15.0, m.gate(7));
    m.record(15.0, 7);
    if (m.health() == Health::kProbation) excluded_after = i + 1;
  }
  EXPECT_EQ(excluded_after, 4);
}

}  // namespace
}  // namespace fednav::fusion
