#pragma once
// Checks shared by the pose-file readers (trajectory_io.cpp, groundtruth_csv.cpp): every failure is a
// ParseError naming the file and the line.

#include <fednav/core/error.hpp>
#include <fednav/core/time.hpp>
#include <fednav/io/text_table.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace fednav::io::detail {

/// Throws FileError when a file has no data rows.
inline void require_rows(const std::vector<TableRow>& rows, const std::string& source, const char* what) {
  if (rows.empty()) throw FileError(source, std::string("no ") + what + " (empty file or only comments)");
}

/// Throws unless the row has exactly `expected` columns.
inline void require_columns(const TableRow& row, std::size_t expected, const std::string& source, const char* layout) {
  if (row.values.size() != expected) {
    throw ParseError(
        source, row.line,
        "expected " + std::to_string(expected) + " columns (" + layout + "), got " + std::to_string(row.values.size()));
  }
}

/// Throws unless the row has at least `minimum` columns and as many as the first row of the file.
inline void require_min_columns(const TableRow& row, const TableRow& first, std::size_t minimum,
                                const std::string& source, const char* layout) {
  if (row.values.size() < minimum) {
    throw ParseError(source, row.line,
                     "expected at least " + std::to_string(minimum) + " columns (" + layout + "), got " +
                         std::to_string(row.values.size()));
  }
  if (row.values.size() != first.values.size()) {
    throw ParseError(source, row.line,
                     "has " + std::to_string(row.values.size()) + " columns, line " + std::to_string(first.line) +
                         " has " + std::to_string(first.values.size()));
  }
}

/// Throws unless `time` is greater than `previous` (or equal, when `allow_repeat`); no check for the
/// first row.
template <class T>
void require_increasing(T time, T previous, bool first, const std::string& source, std::size_t line,
                        bool allow_repeat = false) {
  if (first || time > previous || (allow_repeat && time == previous)) return;
  if (time == previous) throw ParseError(source, line, "duplicate timestamp " + std::to_string(time));
  throw ParseError(
      source, line,
      "timestamp " + std::to_string(time) + " goes back in time (previous " + std::to_string(previous) + ")");
}

/// The unit quaternion w + xi + yj + zk; a zero or overflowing quaternion is an error.
inline Eigen::Quaterniond unit_quaternion(double w, double x, double y, double z, const std::string& source,
                                          std::size_t line) {
  const Eigen::Quaterniond q(w, x, y, z);
  const double norm = q.norm();
  if (!(norm > 1e-9) || !std::isfinite(norm)) {
    throw ParseError(source, line,
                     "quaternion (w x y z) = (" + std::to_string(w) + " " + std::to_string(x) + " " +
                         std::to_string(y) + " " + std::to_string(z) + ") cannot be normalised");
  }
  return q.normalized();
}

/// An EuRoC integer-nanosecond timestamp field, in seconds.
inline Time nanosecond_time(const TableRow& row, const std::string& source) {
  return from_nanoseconds(parse_integer_field(row.first, source, row.line));
}

}  // namespace fednav::io::detail
