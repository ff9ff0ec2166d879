#include <fednav/core/error.hpp>
#include <fednav/eval/statistics.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace fednav::eval {
namespace {

/// The k-th smallest value and the next one, by selection (O(n), no full sort). `values` is
/// reordered.
std::pair<double, double> order_statistics(std::vector<double>& values, std::size_t k) {
  const auto kth = values.begin() + static_cast<std::ptrdiff_t>(k);
  std::nth_element(values.begin(), kth, values.end());
  const double next = k + 1 < values.size() ? *std::min_element(kth + 1, values.end()) : *kth;
  return {*kth, next};
}

/// numpy.percentile's default ("linear"): the value at fractional rank q (n - 1) of the sorted series.
double percentile(std::vector<double>& values, double q) {
  const double rank = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(rank));
  const auto [low, high] = order_statistics(values, below);
  return low + (rank - static_cast<double>(below)) * (high - low);
}

/// numpy.median: the middle value, or the mean of the two middle values.
double median(std::vector<double>& values) {
  const std::size_t n = values.size();
  if (n % 2 == 1) return order_statistics(values, n / 2).first;
  const auto [low, high] = order_statistics(values, n / 2 - 1);
  return 0.5 * (low + high);
}

}  // namespace

double percentile(std::span<const double> values, double q) {
  if (values.empty()) throw Error("percentile: empty series");
  if (!(q >= 0.0 && q <= 1.0)) throw Error("percentile: q must be in [0, 1]");
  std::vector<double> scratch(values.begin(), values.end());
  return percentile(scratch, q);
}

ErrorStatistics compute_statistics(std::span<const double> errors) {
  if (errors.empty()) throw Error("error statistics: no errors to summarise (empty series)");
  if (!std::all_of(errors.begin(), errors.end(), [](double e) { return std::isfinite(e); })) {
    throw Error("error statistics: the error series holds a non-finite value");
  }
  const auto n = static_cast<double>(errors.size());
  ErrorStatistics s;
  s.count = errors.size();
  double sum = 0.0;
  double sum_squares = 0.0;
  for (const double e : errors) {
    sum += e;
    sum_squares += e * e;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_squares / n);
  // Two passes for the deviation, as numpy: no cancellation when the mean is large.
  double sum_deviation = 0.0;
  for (const double e : errors) sum_deviation += (e - s.mean) * (e - s.mean);
  s.std = std::sqrt(sum_deviation / n);
  const auto [min, max] = std::minmax_element(errors.begin(), errors.end());
  s.min = *min;
  s.max = *max;
  std::vector<double> scratch(errors.begin(), errors.end());
  s.median = median(scratch);
  s.p95 = percentile(scratch, 0.95);
  return s;
}

}  // namespace fednav::eval
