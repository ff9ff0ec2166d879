#pragma once
/// @file
/// Ground truth of a fednav dataset, `DIR/groundtruth/data.csv`:
/// `#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z,v_x,v_y,v_z` (position m, Hamilton quaternion w first,
/// velocity m/s, all in the world frame). EuRoC's `state_groundtruth_estimate0/data.csv` (17 columns:
/// the same 11 followed by gyroscope and accelerometer biases) reads unchanged; the extra columns are
/// ignored.

#include <fednav/core/nav_state.hpp>
#include <fednav/io/sample_series.hpp>

#include <string>
#include <vector>

namespace fednav::io {

/// Reads a ground-truth CSV. Lines starting with '#' and blank lines are skipped. Throws FileError
/// (unreadable or empty file) or ParseError naming the file and line: fewer than 11 columns, a
/// non-number, NaN/inf, a timestamp that is not an integer or does not increase, a zero quaternion.
/// Only the time, pose and velocity of each NavState are set.
[[nodiscard]] std::vector<NavState> read_groundtruth_csv(const std::string& path);

/// The ground-truth CSV as a series read from the file at each pass: the whole file is checked here
/// (the errors of read_groundtruth_csv), and only its count and time span are kept.
[[nodiscard]] SampleSeries<NavState> open_groundtruth_csv(const std::string& path);

/// Parses ground-truth CSV text; `source` names it in errors (used by the reader and the fuzzer).
[[nodiscard]] std::vector<NavState> parse_groundtruth_csv(const std::string& text, const std::string& source);

/// Writes states in the 11-column layout (timestamps as integer nanoseconds, full double precision).
/// Throws FileError when the file cannot be written.
void write_groundtruth_csv(const std::string& path, const std::vector<NavState>& states);

}  // namespace fednav::io
