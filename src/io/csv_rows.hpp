#pragma once
// The row checks of the EuRoC-style CSV series (IMU, magnetometer, ground truth), one row at a time:
// shared by the whole-text parsers (parse_imu_csv, ...) and the file-backed series (open_imu_csv, ...),
// so that a file streamed through a run is checked exactly as one read whole.

#include <fednav/core/error.hpp>
#include <fednav/core/nav_state.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/io/sample_series.hpp>
#include <fednav/io/text_table.hpp>

#include <cstddef>
#include <memory>
#include <optional>
#include <string>

namespace fednav::io::detail {

/// `#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z`: 7 columns, integer nanoseconds that increase.
class ImuRows {
 public:
  [[nodiscard]] ImuSample operator()(const TableRow& row, const std::string& source);

 private:
  std::optional<long long> previous_ns_;
};

/// `#timestamp [ns],m_x,m_y,m_z`: 4 columns, integer nanoseconds that increase.
class MagRows {
 public:
  [[nodiscard]] MagnetometerSample operator()(const TableRow& row, const std::string& source);

 private:
  std::optional<long long> previous_ns_;
};

/// `#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z,v_x,v_y,v_z[,...]`: at least 11 columns, as many as
/// the first row, increasing times, a quaternion that normalises.
class GroundtruthRows {
 public:
  [[nodiscard]] NavState operator()(const TableRow& row, const std::string& source);

 private:
  std::optional<TableRow> first_;  // its line and column count (its `first` view is not used)
  Time previous_ = 0.0;
};

/// A forward pass over a CSV file, row by row through `Rows`.
template <class T, class Rows>
class CsvSeriesReader final : public SampleReader<T> {
 public:
  explicit CsvSeriesReader(const std::string& path) : table_(path) {}
  std::optional<T> next() override {
    if (!table_.next(row_)) return std::nullopt;
    return rows_(row_, table_.path());
  }

 private:
  NumericTableReader table_;
  TableRow row_;
  Rows rows_;
};

/// The file-backed series of a CSV; `empty_error`, when set, is the FileError for a file without data rows.
template <class T, class Rows>
[[nodiscard]] SampleSeries<T> csv_series(const std::string& path, const char* empty_error) {
  SampleSeries<T> series =
      SampleSeries<T>::from_reader([path] { return std::make_unique<CsvSeriesReader<T, Rows>>(path); });
  if (series.empty() && empty_error) throw FileError(path, empty_error);
  return series;
}

}  // namespace fednav::io::detail
