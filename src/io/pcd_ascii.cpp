// PCD `DATA ascii` records, read by our own code (PCL's ASCII reader crashes on malformed records).
#include "io/pcd_format.hpp"

#include <fednav/core/error.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>

namespace fednav::io::pcd {
namespace {

/// Index of the first value of field `name` (or of the first of `names` present) in a record, or -1.
long long value_index(const Header& h, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    std::size_t index = 0;
    for (const Field& f : h.fields) {
      if (f.name == name) return static_cast<long long>(index);
      index += f.count;
    }
  }
  return -1;
}

/// One ASCII value of field `f`, as the binary path would hold it (F4 rounded to float).
double parse_value(std::string_view token, const Field& f, const std::string& path, std::size_t line_number) {
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;  // from_chars refuses a leading '+'
  const auto bad = [&](const std::string& why) {
    return ParseError(path, line_number,
                      "field '" + f.name + "' value '" + std::string(token.substr(0, 20)) + "' " + why);
  };
  if (f.type == 'F') {
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ptr != last) throw bad("is not a number");
    if (ec != std::errc()) throw bad("is out of range");
    return f.size == 4 ? static_cast<double>(to_float(v)) : v;
  }
  const int bits = 8 * f.size;
  if (f.type == 'U') {
    unsigned long long v = 0;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || ptr != last) throw bad("is not an unsigned integer");
    if (bits < 64 && v >> bits) throw bad("does not fit U" + std::to_string(f.size));
    return static_cast<double>(v);
  }
  long long v = 0;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || ptr != last) throw bad("is not an integer");
  if (bits < 64 && (v < -(1ll << (bits - 1)) || v >= (1ll << (bits - 1))))
    throw bad("does not fit I" + std::to_string(f.size));
  return static_cast<double>(v);
}

/// Where the cloud's attributes sit in a record (-1: absent), and the field of every value.
struct RecordLayout {
  std::vector<const Field*> field_of;
  long long ix = -1, iy = -1, iz = -1, ii = -1, ir = -1, it = -1;
};

RecordLayout record_layout(const Header& h) {
  RecordLayout l;
  l.field_of.reserve(h.values_per_record);
  for (const Field& f : h.fields) l.field_of.insert(l.field_of.end(), f.count, &f);
  l.ix = value_index(h, {"x"});
  l.iy = value_index(h, {"y"});
  l.iz = value_index(h, {"z"});
  l.ii = value_index(h, {"intensity"});
  l.ir = value_index(h, {"ring"});
  l.it = value_index(h, {"t", "time"});
  return l;
}

/// The values of one record line into `values`; returns how many (0: a blank line).
std::size_t read_record(std::string_view line, const RecordLayout& l, const std::string& path, std::size_t line_number,
                        std::vector<double>& values) {
  std::size_t n = 0, i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j == i) break;
    if (n >= values.size()) {
      throw ParseError(
          path, line_number,
          "ASCII PCD record has more than the " + std::to_string(values.size()) + " values the header declares");
    }
    values[n] = parse_value(line.substr(i, j - i), *l.field_of[n], path, line_number);
    ++n;
    i = j;
  }
  return n;
}

/// Appends the point of one complete record to `out`.
void add_point(const std::vector<double>& values, const RecordLayout& l, const std::string& path,
               std::size_t line_number, cloud::PointCloud& out) {
  const auto at = [&](long long k) { return values[static_cast<std::size_t>(k)]; };
  out.points.emplace_back(at(l.ix), at(l.iy), at(l.iz));
  if (l.ii >= 0) out.intensities.push_back(to_float(at(l.ii)));
  if (l.it >= 0) out.times.push_back(to_float(at(l.it)));
  if (l.ir >= 0) {
    const double r = at(l.ir);
    if (!(r >= 0.0 && r <= 65535.0) || r != std::floor(r)) {
      throw ParseError(path, line_number, "ring value " + std::to_string(r) + " is not an integer in [0, 65535]");
    }
    out.rings.push_back(static_cast<std::uint16_t>(r));
  }
}

}  // namespace

cloud::PointCloud parse_ascii(std::string_view data, const Header& h, const std::string& path) {
  const RecordLayout layout = record_layout(h);
  cloud::PointCloud out;
  out.points.reserve(h.points);
  std::vector<double> values(h.values_per_record);
  std::size_t pos = 0, line_number = h.data_line;
  while (pos < data.size()) {
    std::size_t end = data.find('\n', pos);
    if (end == std::string_view::npos) end = data.size();
    const std::string_view line = data.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    const std::size_t n = read_record(line, layout, path, line_number, values);
    if (n == 0) continue;  // blank line
    if (n != values.size()) {
      throw ParseError(path, line_number,
                       "ASCII PCD record has " + std::to_string(n) + " values, the header declares " +
                           std::to_string(values.size()));
    }
    if (out.points.size() == h.points) {
      throw ParseError(path, line_number,
                       "more ASCII PCD records than the " + std::to_string(h.points) + " POINTS declared");
    }
    add_point(values, layout, path, line_number, out);
  }
  if (out.points.size() < h.points) {
    throw FileError(path, "truncated PCD: " + std::to_string(out.points.size()) +
                              " ASCII records, the header declares " + std::to_string(h.points));
  }
  return out;
}

}  // namespace fednav::io::pcd
