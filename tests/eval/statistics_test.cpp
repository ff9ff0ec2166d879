#include <fednav/core/error.hpp>
#include <fednav/eval/statistics.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace fednav::eval {
namespace {

TEST(Statistics, EqualsHandComputation) {
  // Errors 1, 2, 3, 4, 10: sum 20, sum of squares 130.
  const std::vector<double> e = {3.0, 1.0, 10.0, 2.0, 4.0};
  const ErrorStatistics s = compute_statistics(e);
  EXPECT_EQ(s.count, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 4.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(130.0 / 5.0));
  EXPECT_DOUBLE_EQ(s.median, 3.0);
  // Deviations -3 -2 -1 0 6: squares 9 4 1 0 36 = 50, population std sqrt(10).
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(10.0));
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 10.0);
  // numpy.percentile(e, 95): rank 0.95 * 4 = 3.8 between 4 and 10 -> 4 + 0.8 * 6 = 8.8.
  EXPECT_DOUBLE_EQ(s.p95, 8.8);
}

TEST(Statistics, EvenCountMedianAveragesTheMiddlePair) {
  const std::vector<double> e = {4.0, 1.0, 3.0, 2.0};
  const ErrorStatistics s = compute_statistics(e);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.p95, 3.0 + 0.85 * 1.0);  // rank 2.85
}

TEST(Statistics, SingleValue) {
  const std::vector<double> e = {0.5};
  const ErrorStatistics s = compute_statistics(e);
  EXPECT_DOUBLE_EQ(s.rmse, 0.5);
  EXPECT_DOUBLE_EQ(s.median, 0.5);
  EXPECT_DOUBLE_EQ(s.p95, 0.5);
  EXPECT_DOUBLE_EQ(s.std, 0.0);
}

TEST(Statistics, RejectsEmptyAndNonFinite) {
  EXPECT_THROW((void)compute_statistics({}), Error);
  const std::vector<double> e = {1.0, std::nan("")};
  EXPECT_THROW((void)compute_statistics(e), Error);
}

}  // namespace
}  // namespace fednav::eval

namespace fednav::eval {
namespace {

// numpy.percentile([4, 1, 3, 2, 10], 99): sorted 1 2 3 4 10, rank 0.99 * 4 = 3.96,
// so 4 + 0.96 * (10 - 4) = 9.76; the median is the 0.5 quantile.
TEST(Statistics, PercentileEqualsNumpysLinearRule) {
  const std::vector<double> v{4.0, 1.0, 3.0, 2.0, 10.0};
  EXPECT_DOUBLE_EQ(percentile(v, 0.99), 9.76);
  EXPECT_DOUBLE_EQ(percentile(v, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 1.0), 10.0);
  EXPECT_THROW((void)percentile(std::vector<double>{}, 0.5), Error);
  EXPECT_THROW((void)percentile(v, 1.5), Error);
}

}  // namespace
}  // namespace fednav::eval
