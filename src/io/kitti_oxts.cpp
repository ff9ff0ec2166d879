#include <fednav/core/error.hpp>
#include <fednav/core/so3.hpp>
#include <fednav/io/text_table.hpp>

#include "io/kitti_raw_parts.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <sstream>

namespace fednav::io::detail {
namespace {

// Days from 1970-01-01 to y-m-d of the proleptic Gregorian calendar (Hinnant's days_from_civil).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

bool digits(std::string_view s, std::size_t at, std::size_t n, int& value) {
  if (at + n > s.size()) return false;
  const auto [ptr, ec] = std::from_chars(s.data() + at, s.data() + at + n, value);
  return ec == std::errc() && ptr == s.data() + at + n;
}

}  // namespace

Time parse_kitti_timestamp(std::string_view t, const std::string& source, std::size_t line) {
  while (!t.empty() && (t.back() == '\r' || t.back() == ' ')) t.remove_suffix(1);
  int y = 0, mo = 0, d = 0, h = 0, mi = 0, s = 0;
  const bool shape = t.size() >= 19 && t[4] == '-' && t[7] == '-' && t[10] == ' ' && t[13] == ':' && t[16] == ':';
  if (!shape || !digits(t, 0, 4, y) || !digits(t, 5, 2, mo) || !digits(t, 8, 2, d) || !digits(t, 11, 2, h) ||
      !digits(t, 14, 2, mi) || !digits(t, 17, 2, s) || mo < 1 || mo > 12 || d < 1 || d > 31 || h > 23 || mi > 59 ||
      s > 60) {
    throw ParseError(source, line, "'" + std::string(t) + "' is not a stamp YYYY-MM-DD HH:MM:SS.fffffffff");
  }
  double fraction = 0.0;
  if (t.size() > 19) {
    int frac_digits = 0;
    if (t[19] != '.' || t.size() == 20 || t.size() > 29 || !digits(t, 20, t.size() - 20, frac_digits)) {
      throw ParseError(source, line, "'" + std::string(t) + "': bad fraction of a second");
    }
    fraction = frac_digits * std::pow(10.0, -static_cast<double>(t.size() - 20));
  }
  const std::int64_t days = days_from_civil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d));
  return static_cast<double>(days * 86400 + h * 3600 + mi * 60 + s) + fraction;
}

std::vector<Time> read_kitti_timestamps(const std::string& path) {
  std::istringstream text(read_text_file(path));
  std::vector<Time> times;
  std::string line;
  std::size_t number = 0;
  while (std::getline(text, line)) {
    ++number;
    const Time t = parse_kitti_timestamp(line, path, number);
    if (!times.empty() && !(t > times.back())) {
      throw ParseError(path, number, "stamp " + line + (t == times.back() ? " repeats" : " goes back in time"));
    }
    times.push_back(t);
  }
  if (times.empty()) throw FileError(path, "no stamps (empty file)");
  return times;
}

OxtsRecord read_oxts_file(const std::string& path) {
  const std::string text = read_text_file(path);
  const std::vector<TableRow> rows = parse_numeric_table(text, path);
  if (rows.size() != 1)
    throw FileError(path, "expected one line of 30 numbers, got " + std::to_string(rows.size()) + " lines");
  if (rows[0].values.size() != 30) {
    throw ParseError(
        path, rows[0].line,
        "expected 30 numbers (lat lon alt roll pitch yaw ... orimode), got " + std::to_string(rows[0].values.size()));
  }
  OxtsRecord r{};
  for (std::size_t k = 0; k < 30; ++k) r[k] = rows[0].values[k];
  return r;
}

ImuSample oxts_imu_sample(const OxtsRecord& r, Time time) {
  return ImuSample{time, Eigen::Vector3d(r[17], r[18], r[19]), Eigen::Vector3d(r[11], r[12], r[13])};
}

std::vector<NavState> oxts_states(const std::vector<OxtsRecord>& records, const std::vector<Time>& times) {
  constexpr double kEarthRadius = 6378137.0;  // m, the devkit's
  constexpr double kDeg = std::numbers::pi / 180.0;
  std::vector<NavState> states(records.size());
  if (records.empty()) return states;
  const double scale = std::cos(records.front()[0] * kDeg);
  auto position = [&](const OxtsRecord& r) {
    return Eigen::Vector3d(scale * kEarthRadius * r[1] * kDeg,
                           scale * kEarthRadius * std::log(std::tan((90.0 + r[0]) * std::numbers::pi / 360.0)), r[2]);
  };
  const Eigen::Vector3d origin = position(records.front());
  for (std::size_t k = 0; k < records.size(); ++k) {
    const OxtsRecord& r = records[k];
    const SO3 R = SO3::rot_z(r[5]) * SO3::rot_y(r[4]) * SO3::rot_x(r[3]);
    states[k].time = times[k];
    states[k].T_world_body = SE3(R, position(r) - origin);
    states[k].v_world = Eigen::Vector3d(r[7], r[6], r[10]);
  }
  return states;
}

}  // namespace fednav::io::detail
