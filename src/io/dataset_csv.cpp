#include <fednav/core/error.hpp>
#include <fednav/io/dataset_csv.hpp>
#include <fednav/io/text_table.hpp>

#include "io/csv_rows.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

namespace fednav::io {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

void check_increasing(long long ns, long long previous, bool first, const std::string& path, std::size_t line) {
  if (!first && ns <= previous) {
    throw ParseError(path, line,
                     "timestamp " + std::to_string(ns) + (ns == previous ? " repeats" : " goes back in time"));
  }
}

}  // namespace

std::vector<FileEntry> read_file_list_csv(const std::string& path) {
  std::istringstream text(read_text_file(path));
  std::vector<FileEntry> entries;
  std::string line;
  std::size_t number = 0;
  long long previous = 0;
  while (std::getline(text, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto comma = t.find(',');
    if (comma == std::string::npos) throw ParseError(path, number, "expected 'timestamp [ns],filename'");
    const long long ns = parse_integer_field(trim(t.substr(0, comma)), path, number);
    const std::string name = trim(t.substr(comma + 1));
    if (name.empty() || name.find('/') != std::string::npos) {
      throw ParseError(path, number, "bad file name '" + name + "'");
    }
    check_increasing(ns, previous, entries.empty(), path, number);
    previous = ns;
    entries.push_back({from_nanoseconds(ns), name});
  }
  return entries;
}

void write_file_list_csv(const std::string& path, const std::vector<FileEntry>& entries) {
  std::ofstream out(path);
  if (!out) throw FileError(path, "cannot open file for writing");
  out << "#timestamp [ns],filename\n";
  for (const FileEntry& e : entries) out << to_nanoseconds(e.time) << ',' << e.filename << '\n';
  if (!out) throw FileError(path, "write error");
}

namespace detail {

MagnetometerSample MagRows::operator()(const TableRow& row, const std::string& source) {
  if (row.values.size() != 4) {
    throw ParseError(source, row.line,
                     "expected 4 columns (timestamp ns, m_x, m_y, m_z), got " + std::to_string(row.values.size()));
  }
  const long long ns = parse_integer_field(row.first, source, row.line);
  check_increasing(ns, previous_ns_.value_or(0), !previous_ns_, source, row.line);
  previous_ns_ = ns;
  return {from_nanoseconds(ns), {row.values[1], row.values[2], row.values[3]}};
}

}  // namespace detail

std::vector<MagnetometerSample> read_mag_csv(const std::string& path) {
  const std::string text = read_text_file(path);  // the rows' string_views point into it
  const std::vector<TableRow> rows = parse_numeric_table(text, path);
  std::vector<MagnetometerSample> samples;
  samples.reserve(rows.size());
  detail::MagRows convert;
  for (const TableRow& row : rows) samples.push_back(convert(row, path));
  return samples;
}

SampleSeries<MagnetometerSample> open_mag_csv(const std::string& path) {
  return detail::csv_series<MagnetometerSample, detail::MagRows>(path, nullptr);
}

void write_mag_csv(const std::string& path, const std::vector<MagnetometerSample>& samples) {
  std::ofstream out(path);
  if (!out) throw FileError(path, "cannot open file for writing");
  out << "#timestamp [ns],m_x [uT],m_y [uT],m_z [uT]\n";
  for (const MagnetometerSample& s : samples) {
    out << fmt::format("{},{:.17g},{:.17g},{:.17g}\n", to_nanoseconds(s.time), s.field.x(), s.field.y(), s.field.z());
  }
  if (!out) throw FileError(path, "write error");
}

}  // namespace fednav::io
