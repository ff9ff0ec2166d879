#include <fednav/core/error.hpp>
#include <fednav/core/order_statistics.hpp>
#include <fednav/eval/statistics.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace fednav::eval {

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
  s.median = median(errors);
  s.p95 = percentile(errors, 0.95);
  return s;
}

}  // namespace fednav::eval
