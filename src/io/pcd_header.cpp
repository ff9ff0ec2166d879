// PCD header: parsed and checked by our own code (see pcd_format.hpp).
#include "io/pcd_format.hpp"

#include <fednav/core/error.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace fednav::io::pcd {
namespace {

constexpr unsigned long long kMaxPoints = 1ull << 32;
constexpr std::size_t kMaxPointStep = 1000000;
constexpr std::size_t kMaxCount = 100000;

std::vector<std::string_view> tokens_of(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

/// "line N 'FIELDS x y z'" for messages (the line cut to 40 bytes).
std::string where(std::size_t line_number, std::string_view line) {
  return "header line " + std::to_string(line_number) + " '" + std::string(line.substr(0, 40)) + "'";
}

unsigned long long whole_number(std::string_view token, const std::string& path, std::size_t line_number,
                                std::string_view line) {
  unsigned long long v = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  if (ec != std::errc() || ptr != token.data() + token.size()) {
    throw FileError(
        path, where(line_number, line) + ": '" + std::string(token.substr(0, 20)) + "' is not a non-negative integer");
  }
  return v;
}

/// The header lines up to DATA, as written: the lists kept as tokens (checked once all are read),
/// the single values already in `h`.
struct RawHeader {
  Header h;
  std::vector<std::string_view> names, sizes, types, counts;
  std::size_t size_line = 0, count_line = 0;
  std::string_view size_text, count_text;
  bool has_width = false, has_points = false, found_data = false;
};

/// VIEWPOINT tx ty tz qw qx qy qz: checked (a garbled header is refused) but not applied, as PCL does.
void check_viewpoint(const std::vector<std::string_view>& t, const std::string& path, std::size_t line_number,
                     std::string_view line) {
  bool ok = t.size() == 8;
  for (std::size_t k = 1; ok && k < t.size(); ++k) {
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(t[k].data(), t[k].data() + t[k].size(), v);
    ok = ec == std::errc() && ptr == t[k].data() + t[k].size() && std::isfinite(v);
  }
  if (!ok) throw FileError(path, where(line_number, line) + ": expected 7 numbers (tx ty tz qw qx qy qz)");
}

/// Records one header line (tokens `t`, not empty, not a comment) in `r`.
void read_header_line(const std::vector<std::string_view>& t, const std::string& path, std::size_t line_number,
                      std::string_view line, RawHeader& r) {
  const std::string_view key = t[0];
  const auto single = [&]() {
    if (t.size() != 2) throw FileError(path, where(line_number, line) + ": expected one value");
    return whole_number(t[1], path, line_number, line);
  };
  const auto list = [&](std::vector<std::string_view>& into) {
    if (!into.empty()) throw FileError(path, where(line_number, line) + ": " + std::string(key) + " given twice");
    into.assign(t.begin() + 1, t.end());
    if (into.empty()) throw FileError(path, where(line_number, line) + ": no values");
  };
  if (key == "FIELDS") {
    list(r.names);
  } else if (key == "SIZE") {
    list(r.sizes);
    r.size_line = line_number;
    r.size_text = line;
  } else if (key == "TYPE") {
    list(r.types);
  } else if (key == "COUNT") {
    list(r.counts);
    r.count_line = line_number;
    r.count_text = line;
  } else if (key == "WIDTH") {
    r.h.width = single();
    r.has_width = true;
  } else if (key == "HEIGHT") {
    r.h.height = single();
  } else if (key == "POINTS") {
    r.h.points = single();
    r.has_points = true;
  } else if (key == "DATA") {
    if (t.size() != 2) throw FileError(path, where(line_number, line) + ": expected one DATA kind");
    r.h.data = std::string(t[1]);
    r.h.data_line = line_number;
    r.found_data = true;
  } else if (key == "VIEWPOINT") {
    check_viewpoint(t, path, line_number, line);
  } else if (key != "VERSION") {
    throw FileError(path, "not a PCD file (unexpected " + where(line_number, line) + ")");
  }
}

/// The lines of `bytes` up to and including DATA; data_offset is the first byte after it.
RawHeader read_header_lines(std::string_view all, const std::string& path) {
  RawHeader r;
  std::size_t pos = 0, line_number = 0;
  while (pos < all.size() && !r.found_data) {
    std::size_t end = all.find('\n', pos);
    if (end == std::string_view::npos) end = all.size();
    const std::string_view line = all.substr(pos, end - pos);
    pos = std::min(end + 1, all.size());
    ++line_number;
    const std::vector<std::string_view> t = tokens_of(line);
    if (t.empty() || t[0][0] == '#') continue;
    read_header_line(t, path, line_number, line, r);
  }
  if (!r.found_data) throw FileError(path, "PCD header has no DATA line (not a PCD file, or truncated)");
  r.h.data_offset = pos;
  return r;
}

/// Field i of FIELDS / SIZE / TYPE / COUNT, placed after the fields before it in `h`.
Field make_field(const RawHeader& r, std::size_t i, const std::string& path, Header& h) {
  Field f;
  f.name = std::string(r.names[i]);
  const unsigned long long s = whole_number(r.sizes[i], path, r.size_line, r.size_text);
  const char type = r.types[i].size() == 1 ? r.types[i][0] : '?';
  const bool ok =
      (type == 'F' && (s == 4 || s == 8)) || ((type == 'I' || type == 'U') && (s == 1 || s == 2 || s == 4 || s == 8));
  if (!ok) {
    throw FileError(path, "PCD field '" + f.name + "' has unsupported SIZE " + std::string(r.sizes[i].substr(0, 20)) +
                              " / TYPE " + std::string(r.types[i].substr(0, 20)));
  }
  f.size = static_cast<int>(s);
  f.type = type;
  f.count = r.counts.empty() ? 1 : whole_number(r.counts[i], path, r.count_line, r.count_text);
  if (f.count < 1 || f.count > kMaxCount) throw FileError(path, "PCD field '" + f.name + "' has a bad COUNT");
  f.offset = h.point_step;
  h.point_step += f.count * static_cast<std::size_t>(f.size);
  h.values_per_record += f.count;
  if (h.point_step > kMaxPointStep) {
    throw FileError(path, "PCD point record of more than " + std::to_string(kMaxPointStep) + " bytes is implausible");
  }
  return f;
}

/// The fields of `r` into `h` (offsets, record size); x, y and z must be among them.
void add_fields(const RawHeader& r, const std::string& path, Header& h) {
  if (r.names.empty()) throw FileError(path, "PCD header has no FIELDS");
  if (!r.has_width) throw FileError(path, "PCD header has no WIDTH");
  const std::size_t n = r.names.size();
  if (r.sizes.size() != n || r.types.size() != n || (!r.counts.empty() && r.counts.size() != n)) {
    throw FileError(path, "PCD header: FIELDS, SIZE, TYPE and COUNT have different lengths");
  }
  bool x = false, y = false, z = false;
  for (std::size_t i = 0; i < n; ++i) {
    const Field f = make_field(r, i, path, h);
    x = x || f.name == "x";
    y = y || f.name == "y";
    z = z || f.name == "z";
    h.fields.push_back(f);
  }
  if (!x || !y || !z) throw FileError(path, "PCD has no x, y, z fields");
}

/// WIDTH x HEIGHT within bounds and equal to POINTS (POINTS defaults to it).
void check_point_count(bool has_points, const std::string& path, Header& h) {
  if (h.width > kMaxPoints || h.height > kMaxPoints || (h.height != 0 && h.width > kMaxPoints / h.height)) {
    throw FileError(path, "PCD WIDTH x HEIGHT is implausibly large");
  }
  if (!has_points) h.points = h.width * h.height;
  if (h.points != h.width * h.height) {
    throw FileError(path, "PCD POINTS " + std::to_string(h.points) + " differs from WIDTH x HEIGHT " +
                              std::to_string(h.width * h.height));
  }
}

/// The two block sizes that start binary_compressed data, checked against the file and the header.
void check_compressed_sizes(const std::string& bytes, const Header& h, unsigned long long available,
                            unsigned long long need, const std::string& path) {
  if (h.points == 0) return;
  if (available < 8) throw FileError(path, "truncated PCD: no compressed block sizes");
  std::uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, bytes.data() + h.data_offset, 4);
  std::memcpy(&uncompressed, bytes.data() + h.data_offset + 4, 4);
  if (compressed > available - 8) {
    throw FileError(path, "truncated PCD: compressed block of " + std::to_string(compressed) + " bytes, " +
                              std::to_string(available - 8) + " in the file");
  }
  if (compressed == 0) throw FileError(path, "corrupt PCD: empty compressed block");
  // LZF turns 3 bytes into at most 264 (a long back reference): a larger ratio is a lie.
  if (static_cast<unsigned long long>(uncompressed) > 88ull * compressed + 32) {
    throw FileError(path, "corrupt PCD: " + std::to_string(compressed) + " compressed bytes cannot hold " +
                              std::to_string(uncompressed));
  }
  if (uncompressed != need) {
    throw FileError(path, "corrupt PCD: uncompressed size " + std::to_string(uncompressed) + " differs from " +
                              std::to_string(need) + " (points x point size)");
  }
}

/// The DATA kind known and the bytes after the header enough for the declared points.
void check_data_size(const std::string& bytes, const Header& h, const std::string& path) {
  const unsigned long long available = bytes.size() - h.data_offset;
  const unsigned long long need = h.points * h.point_step;
  if (h.data == "binary") {
    if (available < need) {
      throw FileError(path, "truncated PCD: " + std::to_string(h.points) + " points need " + std::to_string(need) +
                                " bytes of data, the file has " + std::to_string(available));
    }
  } else if (h.data == "binary_compressed") {
    check_compressed_sizes(bytes, h, available, need, path);
  } else if (h.data == "ascii") {
    // Each record takes at least one byte.
    if (h.points > available) {
      throw FileError(path, "truncated PCD: " + std::to_string(h.points) + " ASCII records declared in " +
                                std::to_string(available) + " bytes");
    }
  } else {
    throw FileError(path,
                    "unknown PCD DATA kind '" + h.data.substr(0, 40) + "' (line " + std::to_string(h.data_line) + ")");
  }
}

}  // namespace

Header parse_header(const std::string& bytes, const std::string& path) {
  if (bytes.empty()) throw FileError(path, "empty file");
  const RawHeader raw = read_header_lines(bytes, path);
  Header h = raw.h;
  add_fields(raw, path, h);
  check_point_count(raw.has_points, path, h);
  check_data_size(bytes, h, path);
  return h;
}

}  // namespace fednav::io::pcd
