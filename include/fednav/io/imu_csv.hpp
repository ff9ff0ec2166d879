#pragma once
/// @file
/// IMU logs in the EuRoC/ASL CSV layout: `#timestamp [ns],w_x,w_y,w_z [rad/s],a_x,a_y,a_z [m/s^2]`.
/// Real EuRoC `imu0/data.csv` files and the simulator's output share it.

#include <fednav/core/sensor_data.hpp>
#include <fednav/io/sample_series.hpp>

#include <string>
#include <vector>

namespace fednav::io {

/// Reads an IMU CSV. Lines starting with '#' and blank lines are skipped. Throws ParseError (file and
/// line named) on a wrong column count, a non-number, NaN/inf, or a timestamp that does not increase.
[[nodiscard]] std::vector<ImuSample> read_imu_csv(const std::string& path);

/// The IMU CSV as a series read from the file at each pass: the whole file is checked here (the
/// errors of read_imu_csv), and only its count and time span are kept.
[[nodiscard]] SampleSeries<ImuSample> open_imu_csv(const std::string& path);

/// Parses IMU CSV text; `source` names it in errors (used by read_imu_csv and the fuzzer).
[[nodiscard]] std::vector<ImuSample> parse_imu_csv(const std::string& text, const std::string& source);

/// Writes samples in the same layout (timestamps as integer nanoseconds). Throws FileError.
void write_imu_csv(const std::string& path, const std::vector<ImuSample>& samples);

}  // namespace fednav::io
