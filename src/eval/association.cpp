#include <fednav/core/error.hpp>
#include <fednav/eval/association.hpp>

#include <cmath>
#include <string>
#include <utility>

namespace fednav::eval {
namespace {

using Poses = std::span<const TimedPose>;

/// evo's `argmin |stamps - t|` for non-decreasing queries t: the first index of the smallest
/// difference. `times` is sorted, so the minimum sits at a neighbour of t's lower bound; `cursor`
/// (that lower bound) only moves forward, which makes a whole association one merge, O(n + m).
/// Walking left over equal differences reproduces numpy's first-index rule for repeated times.
class NearestTime {
 public:
  explicit NearestTime(std::vector<Time> times) : times_(std::move(times)) {}

  [[nodiscard]] std::size_t operator()(Time t) {
    while (cursor_ < times_.size() && times_[cursor_] < t) ++cursor_;
    std::size_t best = cursor_ == times_.size() ? cursor_ - 1 : cursor_;
    while (best > 0 && diff(best - 1, t) <= diff(best, t)) --best;
    return best;
  }
  [[nodiscard]] Time time(std::size_t i) const { return times_[i]; }

 private:
  [[nodiscard]] double diff(std::size_t i, Time t) const { return std::abs(times_[i] - t); }

  std::vector<Time> times_;  // contiguous copy: the search touches times only
  std::size_t cursor_ = 0;
};

void require_ordered(Poses poses, const char* name) {
  if (poses.empty()) throw Error(std::string("association: the ") + name + " has no poses");
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (!std::isfinite(poses[i].time)) {
      throw Error(std::string("association: the ") + name + "'s time at pose " + std::to_string(i) + " is not finite");
    }
    if (i > 0 && poses[i].time < poses[i - 1].time) {
      throw Error(std::string("association: the ") + name + "'s time goes back at pose " + std::to_string(i) + " (" +
                  std::to_string(poses[i].time) + " s after " + std::to_string(poses[i - 1].time) + " s)");
    }
  }
}

void add_pair(PosePairs& pairs, Poses ref, std::size_t i_ref, Poses est, std::size_t i_est) {
  pairs.times.push_back(est[i_est].time);
  pairs.ref.push_back(ref[i_ref].T_world_body);
  pairs.est.push_back(est[i_est].T_world_body);
  pairs.ref_index.push_back(i_ref);
  pairs.est_index.push_back(i_est);
}

std::string time_range(Poses poses) {
  return "[" + std::to_string(poses.front().time) + ", " + std::to_string(poses.back().time) + "] s";
}

}  // namespace

void PosePairs::reserve(std::size_t n) {
  times.reserve(n);
  ref.reserve(n);
  est.reserve(n);
  ref_index.reserve(n);
  est_index.reserve(n);
}

PosePairs associate_by_time(Poses ref, Poses est, const AssociationConfig& config) {
  require_ordered(ref, "reference");
  require_ordered(est, "estimate");
  if (!(config.max_dt > 0.0)) throw Error("association: max_dt must be positive, got " + std::to_string(config.max_dt));
  PosePairs pairs;
  // evo iterates over the shorter list and searches the longer one (equal lengths: the estimate is
  // the shorter).
  const bool est_is_short = est.size() <= ref.size();
  const Poses shorter = est_is_short ? est : ref;
  const Poses longer = est_is_short ? ref : est;
  std::vector<Time> longer_times(longer.size());
  for (std::size_t j = 0; j < longer.size(); ++j) longer_times[j] = longer[j].time;
  NearestTime nearest(std::move(longer_times));
  pairs.reserve(shorter.size());
  for (std::size_t i = 0; i < shorter.size(); ++i) {
    const std::size_t j = nearest(shorter[i].time);
    if (!(std::abs(nearest.time(j) - shorter[i].time) <= config.max_dt)) continue;
    if (est_is_short) {
      add_pair(pairs, ref, j, est, i);
    } else {
      add_pair(pairs, ref, i, est, j);
    }
  }
  if (pairs.size() == 0) {
    throw Error("association: no overlapping timestamps within max_dt = " + std::to_string(config.max_dt) +
                " s (reference " + time_range(ref) + ", estimate " + time_range(est) + ")");
  }
  return pairs;
}

PosePairs associate_by_index(Poses ref, Poses est) {
  if (ref.empty() || est.empty()) throw Error("association: the reference or the estimate has no poses");
  if (ref.size() != est.size()) {
    throw Error("association by index: the reference has " + std::to_string(ref.size()) + " poses, the estimate " +
                std::to_string(est.size()) + " (files without timestamps must have one pose per frame each)");
  }
  PosePairs pairs;
  pairs.reserve(ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) add_pair(pairs, ref, i, est, i);
  return pairs;
}

}  // namespace fednav::eval
