#pragma once
/// @file
/// The one clock of fednav.
///
/// Every timestamp in the library is a `Time`: seconds as a double, on the clock of the recording
/// (UNIX time for real recordings, time since start for simulated ones). A double holds UNIX time
/// to about 0.2 µs, far below any sensor period here. Integer nanoseconds appear only in file names
/// and CSV columns of the EuRoC layout; `from_nanoseconds` / `to_nanoseconds` convert at that edge.

#include <cmath>
#include <cstdint>

namespace fednav {

/// Seconds on the recording's clock.
using Time = double;

/// Converts integer nanoseconds (EuRoC CSV columns, file names) to `Time`.
[[nodiscard]] constexpr Time from_nanoseconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

/// Converts `Time` to integer nanoseconds, rounded to the nearest nanosecond.
[[nodiscard]] inline std::int64_t to_nanoseconds(Time t) { return std::llround(t * 1e9); }

}  // namespace fednav
