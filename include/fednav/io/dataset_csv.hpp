#pragma once
/// @file
/// The small CSV files of a dataset besides the IMU and ground truth:
/// - file lists `cam0/data.csv` and `lidar0/data.csv`: `#timestamp [ns],filename`;
/// - magnetometer `mag0/data.csv`: `#timestamp [ns],m_x,m_y,m_z [uT]`.

#include <fednav/core/sensor_data.hpp>
#include <fednav/core/time.hpp>
#include <fednav/io/sample_series.hpp>

#include <string>
#include <vector>

namespace fednav::io {

/// One row of a file list: a timestamp and a file name relative to the list's `data/` folder.
struct FileEntry {
  Time time = 0.0;
  std::string filename;
  double exposure = 0.0;  ///< s, an image's exposure time when the layout gives one (TUM mono); 0 = not given
};

/// Reads a file list. Throws ParseError (file and line named) on a bad timestamp, a missing file
/// name, or a timestamp that does not increase.
[[nodiscard]] std::vector<FileEntry> read_file_list_csv(const std::string& path);
/// Writes a file list.
void write_file_list_csv(const std::string& path, const std::vector<FileEntry>& entries);

/// Reads a magnetometer CSV (4 columns). Throws ParseError as read_imu_csv does.
[[nodiscard]] std::vector<MagnetometerSample> read_mag_csv(const std::string& path);
/// The magnetometer CSV as a series read from the file at each pass (checked whole here; an empty
/// file is an empty series).
[[nodiscard]] SampleSeries<MagnetometerSample> open_mag_csv(const std::string& path);
/// Writes a magnetometer CSV.
void write_mag_csv(const std::string& path, const std::vector<MagnetometerSample>& samples);

}  // namespace fednav::io
