#pragma once
/// @file
/// Summary statistics of an error series, as evo reports them (`Result.stats`), plus the 95th
/// percentile the paper's tables quote.

#include <fednav/core/order_statistics.hpp>

#include <cstddef>
#include <span>

namespace fednav::eval {

/// Statistics of a non-empty series of errors (the unit is the series').
struct ErrorStatistics {
  double rmse = 0.0;      ///< sqrt(mean(e²))
  double mean = 0.0;      ///< arithmetic mean
  double median = 0.0;    ///< middle value; mean of the two middle values for an even count (numpy.median)
  double std = 0.0;       ///< population standard deviation, sqrt(mean((e - mean)²)) (numpy.std, ddof = 0)
  double min = 0.0;       ///< smallest error
  double max = 0.0;       ///< largest error
  double p95 = 0.0;       ///< 95th percentile, linear interpolation between order statistics (numpy.percentile)
  std::size_t count = 0;  ///< number of errors
};

/// Computes the statistics of `errors`; throws fednav::Error when it is empty or holds a non-finite
/// value. O(n) (selection on a copy, no sort).
[[nodiscard]] ErrorStatistics compute_statistics(std::span<const double> errors);

/// numpy.percentile (core/order_statistics.hpp), beside the statistics it belongs with.
using fednav::percentile;

}  // namespace fednav::eval
