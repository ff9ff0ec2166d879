#pragma once
/// @file
/// The sub-filters of the federation by name: the navigator's API (health(), monitor()) and the
/// main filter's inputs take a SubFilterKind, and the per-sub-filter arrays (beta(), the stats) are
/// indexed by index(kind).

#include <array>
#include <cstddef>

namespace fednav::fusion {

/// The sub-filters of the federation, in the order of their ids (health(), beta(), the stats arrays).
enum class SubFilterKind { kLidar = 0, kVisual = 1, kOdometry = 2, kGnss = 3 };
/// Number of sub-filters.
inline constexpr int kSubFilterCount = 4;
/// Every sub-filter, in id order.
inline constexpr std::array<SubFilterKind, kSubFilterCount> kSubFilterKinds{
    SubFilterKind::kLidar, SubFilterKind::kVisual, SubFilterKind::kOdometry, SubFilterKind::kGnss};
/// The position of `kind` in the per-sub-filter arrays (beta(), NavigatorStats, ...).
[[nodiscard]] constexpr std::size_t index(SubFilterKind kind) { return static_cast<std::size_t>(kind); }
/// "lidar", "visual", "odometry", "gnss".
[[nodiscard]] const char* to_string(SubFilterKind kind);

}  // namespace fednav::fusion
