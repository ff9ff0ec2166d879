#pragma once
/// @file
/// Medians and percentiles by selection (std::nth_element: O(n), no full sort), the one
/// implementation every module uses: the upper median that estimators take as a robust middle
/// (depth scales, frame rates, parallax), and numpy's median and percentile that evaluation and
/// benchmarks report.

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

namespace fednav {

/// The upper median of `values`: the value of rank ⌊n/2⌋ (for an even count the larger of the two
/// middle values, no interpolation), or `fallback` when `values` is empty.
template <typename T>
[[nodiscard]] T upper_median(std::vector<T> values, T fallback) {
  if (values.empty()) return fallback;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

/// numpy.median: the middle value, or the mean of the two middle values; throws fednav::Error for
/// an empty series.
[[nodiscard]] double median(std::span<const double> values);

/// The q-quantile (q in [0, 1]) as numpy.percentile computes it by default (linear interpolation
/// between order statistics); throws fednav::Error for an empty series or q outside [0, 1].
[[nodiscard]] double percentile(std::span<const double> values, double q);

}  // namespace fednav
