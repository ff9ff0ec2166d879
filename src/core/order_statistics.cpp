#include <fednav/core/error.hpp>
#include <fednav/core/order_statistics.hpp>

#include <cmath>
#include <utility>

namespace fednav {
namespace {

/// The k-th smallest value and the next one, by selection. `values` is reordered.
std::pair<double, double> order_statistics(std::vector<double>& values, std::size_t k) {
  const auto kth = values.begin() + static_cast<std::ptrdiff_t>(k);
  std::nth_element(values.begin(), kth, values.end());
  const double next = k + 1 < values.size() ? *std::min_element(kth + 1, values.end()) : *kth;
  return {*kth, next};
}

}  // namespace

double median(std::span<const double> values) {
  if (values.empty()) throw Error("median: empty series");
  std::vector<double> scratch(values.begin(), values.end());
  const std::size_t n = scratch.size();
  if (n % 2 == 1) return order_statistics(scratch, n / 2).first;
  const auto [low, high] = order_statistics(scratch, n / 2 - 1);
  return 0.5 * (low + high);
}

double percentile(std::span<const double> values, double q) {
  if (values.empty()) throw Error("percentile: empty series");
  if (!(q >= 0.0 && q <= 1.0)) throw Error("percentile: q must be in [0, 1]");
  std::vector<double> scratch(values.begin(), values.end());
  // The value at fractional rank q (n - 1) of the sorted series.
  const double rank = q * static_cast<double>(scratch.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(rank));
  const auto [low, high] = order_statistics(scratch, below);
  return low + (rank - static_cast<double>(below)) * (high - low);
}

}  // namespace fednav
