#include <fednav/core/error.hpp>
#include <fednav/io/imu_csv.hpp>
#include <fednav/io/text_table.hpp>

#include "io/csv_rows.hpp"

#include <fmt/format.h>

#include <fstream>

namespace fednav::io {

namespace detail {

ImuSample ImuRows::operator()(const TableRow& row, const std::string& source) {
  if (row.values.size() != 7) {
    throw ParseError(
        source, row.line,
        "expected 7 columns (timestamp ns, w_x, w_y, w_z, a_x, a_y, a_z), got " + std::to_string(row.values.size()));
  }
  const long long ns = parse_integer_field(row.first, source, row.line);
  if (previous_ns_ && ns <= *previous_ns_) {
    throw ParseError(source, row.line,
                     ns == *previous_ns_ ? "duplicate timestamp " + std::to_string(ns)
                                         : "timestamp " + std::to_string(ns) + " goes back in time");
  }
  previous_ns_ = ns;
  ImuSample s;
  s.time = from_nanoseconds(ns);
  s.angular_velocity = {row.values[1], row.values[2], row.values[3]};
  s.specific_force = {row.values[4], row.values[5], row.values[6]};
  return s;
}

}  // namespace detail

namespace {
constexpr const char* kNoSamples = "no IMU samples (empty file or only comments)";
}  // namespace

std::vector<ImuSample> parse_imu_csv(const std::string& text, const std::string& source) {
  const std::vector<TableRow> rows = parse_numeric_table(text, source);
  if (rows.empty()) throw FileError(source, kNoSamples);
  std::vector<ImuSample> samples;
  samples.reserve(rows.size());
  detail::ImuRows convert;
  for (const TableRow& row : rows) samples.push_back(convert(row, source));
  return samples;
}

std::vector<ImuSample> read_imu_csv(const std::string& path) { return parse_imu_csv(read_text_file(path), path); }

SampleSeries<ImuSample> open_imu_csv(const std::string& path) {
  return detail::csv_series<ImuSample, detail::ImuRows>(path, kNoSamples);
}

void write_imu_csv(const std::string& path, const std::vector<ImuSample>& samples) {
  std::ofstream out(path);
  if (!out) throw FileError(path, "cannot open file for writing");
  out << "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
         "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";
  for (const ImuSample& s : samples) {
    out << fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", to_nanoseconds(s.time),
                       s.angular_velocity.x(), s.angular_velocity.y(), s.angular_velocity.z(), s.specific_force.x(),
                       s.specific_force.y(), s.specific_force.z());
  }
  if (!out) throw FileError(path, "write error");
}

}  // namespace fednav::io
