// PCD files through PCL's io (the only file that includes PCL headers in the io module).
#include <fednav/core/error.hpp>
#include <fednav/io/cloud_io.hpp>

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/exceptions.h>
#include <pcl/io/pcd_io.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

namespace fednav::io {
namespace {

/// The parts of a PCD header we check before handing the file to PCL.
struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<int> sizes;
  std::vector<char> types;
  std::vector<long long> counts;
  unsigned long long width = 0, height = 1, points = 0;
  bool has_points = false;
  std::string data;
  std::size_t data_offset = 0;  ///< first byte after the DATA line
};

/// Checks that ASCII data has one record of numbers per line, each with the header's number of values
/// (the sum of COUNT): PCL's ASCII reader crashes on some malformed records (found by fuzz_pcd).
void check_ascii_records(const std::string& path, std::string_view data, const PcdHeader& h) {
  long long values_per_record = 0;
  for (long long count : h.counts) values_per_record += count;
  unsigned long long records = 0;
  std::size_t pos = 0;
  while (pos < data.size() && records < h.points) {
    const std::size_t end = std::min(data.find('\n', pos), data.size());
    const std::string_view line = data.substr(pos, end - pos);
    pos = end + 1;
    long long values = 0;
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      if (i >= line.size()) break;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
      double value = 0.0;
      const auto [ptr, ec] = std::from_chars(line.data() + i, line.data() + j, value);
      if (ec != std::errc() || ptr != line.data() + j) {
        throw FileError(path, "ASCII PCD record " + std::to_string(records + 1) + ": '" +
                                  std::string(line.substr(i, std::min<std::size_t>(j - i, 20))) + "' is not a number");
      }
      ++values;
      i = j;
    }
    if (values == 0) continue;  // blank line
    if (values != values_per_record) {
      throw FileError(path, "ASCII PCD record " + std::to_string(records + 1) + " has " + std::to_string(values) +
                                " values, the header declares " + std::to_string(values_per_record));
    }
    ++records;
  }
  if (records < h.points) {
    throw FileError(path, "truncated PCD: " + std::to_string(records) + " ASCII records, the header declares " +
                              std::to_string(h.points));
  }
}

/// Reads and checks the header of `path`; also checks that the binary data is all there. PCL's
/// own reader trusts the header (and can read past the end on a lying binary_compressed block).
PcdHeader check_pcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string bytes = std::move(buffer).str();
  if (bytes.empty()) throw FileError(path, "empty file");
  PcdHeader h;
  std::size_t pos = 0;
  bool found_data = false;
  while (pos < bytes.size() && !found_data) {
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    std::string line = bytes.substr(pos, end - pos);
    pos = std::min(end + 1, bytes.size());
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "FIELDS") {
      for (std::string f; ls >> f;) h.fields.push_back(f);
    } else if (key == "SIZE") {
      for (int s; ls >> s;) h.sizes.push_back(s);
    } else if (key == "TYPE") {
      for (std::string t; ls >> t;) h.types.push_back(t.size() == 1 ? t[0] : '?');
    } else if (key == "COUNT") {
      for (long long c; ls >> c;) h.counts.push_back(c);
    } else if (key == "WIDTH") {
      ls >> h.width;
    } else if (key == "HEIGHT") {
      ls >> h.height;
    } else if (key == "POINTS") {
      ls >> h.points;
      h.has_points = true;
    } else if (key == "DATA") {
      ls >> h.data;
      found_data = true;
    } else if (key != "VERSION" && key != "VIEWPOINT") {
      throw FileError(path, "not a PCD file (unexpected header line '" + line.substr(0, 40) + "')");
    }
    if (ls.bad()) throw FileError(path, "bad PCD header line '" + line.substr(0, 40) + "'");
  }
  if (!found_data) throw FileError(path, "PCD header has no DATA line (not a PCD file, or truncated)");
  h.data_offset = pos;
  const std::size_t n = h.fields.size();
  if (n == 0) throw FileError(path, "PCD header has no FIELDS");
  if (h.counts.empty()) h.counts.assign(n, 1);
  if (h.sizes.size() != n || h.types.size() != n || h.counts.size() != n) {
    throw FileError(path, "PCD header: FIELDS, SIZE, TYPE and COUNT have different lengths");
  }
  unsigned long long step = 0;
  bool x = false, y = false, z = false;
  for (std::size_t i = 0; i < n; ++i) {
    const int s = h.sizes[i];
    const char t = h.types[i];
    const bool ok = (t == 'F' && (s == 4 || s == 8)) || ((t == 'I' || t == 'U') && (s == 1 || s == 2 || s == 4 || s == 8));
    if (!ok) throw FileError(path, "PCD field '" + h.fields[i] + "' has unsupported SIZE/TYPE");
    if (h.counts[i] < 1 || h.counts[i] > 100000) throw FileError(path, "PCD field '" + h.fields[i] + "' has a bad COUNT");
    step += static_cast<unsigned long long>(s) * static_cast<unsigned long long>(h.counts[i]);
    x = x || h.fields[i] == "x";
    y = y || h.fields[i] == "y";
    z = z || h.fields[i] == "z";
  }
  if (!x || !y || !z) throw FileError(path, "PCD has no x, y, z fields");
  if (step > 1000000) throw FileError(path, "PCD point record of " + std::to_string(step) + " bytes is implausibly large");
  constexpr unsigned long long max_points = 1ull << 32;
  if (h.width > max_points || h.height > max_points || (h.height != 0 && h.width > max_points / h.height)) {
    throw FileError(path, "PCD WIDTH x HEIGHT is implausibly large");
  }
  if (!h.has_points) h.points = h.width * h.height;
  if (h.points != h.width * h.height) throw FileError(path, "PCD POINTS differs from WIDTH x HEIGHT");
  const unsigned long long available = bytes.size() - h.data_offset;
  if (h.data == "binary") {
    if (available < h.points * step) {
      throw FileError(path, "truncated PCD: " + std::to_string(h.points) + " points need " +
                                std::to_string(h.points * step) + " bytes of data, the file has " + std::to_string(available));
    }
  } else if (h.data == "binary_compressed") {
    if (h.points > 0) {
      if (available < 8) throw FileError(path, "truncated PCD: no compressed block sizes");
      std::uint32_t compressed = 0, uncompressed = 0;
      std::memcpy(&compressed, bytes.data() + h.data_offset, 4);
      std::memcpy(&uncompressed, bytes.data() + h.data_offset + 4, 4);
      if (compressed > available - 8) {
        throw FileError(path, "truncated PCD: compressed block of " + std::to_string(compressed) + " bytes, " +
                                  std::to_string(available - 8) + " in the file");
      }
      if (uncompressed != h.points * step) {
        throw FileError(path, "corrupt PCD: uncompressed size " + std::to_string(uncompressed) + " differs from " +
                                  std::to_string(h.points * step) + " (points x point size)");
      }
    }
  } else if (h.data == "ascii") {
    if (h.points > available) throw FileError(path, "truncated PCD: fewer bytes than declared points");
    check_ascii_records(path, std::string_view(bytes).substr(h.data_offset), h);
  } else {
    throw FileError(path, "unknown PCD DATA kind '" + h.data + "'");
  }
  return h;
}

double field_value(const std::uint8_t* p, std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: { std::int8_t v; std::memcpy(&v, p, 1); return v; }
    case pcl::PCLPointField::UINT8: { std::uint8_t v; std::memcpy(&v, p, 1); return v; }
    case pcl::PCLPointField::INT16: { std::int16_t v; std::memcpy(&v, p, 2); return v; }
    case pcl::PCLPointField::UINT16: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
    case pcl::PCLPointField::INT32: { std::int32_t v; std::memcpy(&v, p, 4); return v; }
    case pcl::PCLPointField::UINT32: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
    case pcl::PCLPointField::FLOAT32: { float v; std::memcpy(&v, p, 4); return v; }
    case pcl::PCLPointField::FLOAT64: { double v; std::memcpy(&v, p, 8); return v; }
    default: return std::nan("");
  }
}

std::size_t datatype_size(std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8:
    case pcl::PCLPointField::UINT8: return 1;
    case pcl::PCLPointField::INT16:
    case pcl::PCLPointField::UINT16: return 2;
    case pcl::PCLPointField::INT32:
    case pcl::PCLPointField::UINT32:
    case pcl::PCLPointField::FLOAT32: return 4;
    case pcl::PCLPointField::FLOAT64: return 8;
    default: return 0;
  }
}

const pcl::PCLPointField* find_field(const pcl::PCLPointCloud2& c, std::initializer_list<const char*> names) {
  for (const char* name : names) {
    for (const auto& f : c.fields) {
      if (f.name == name) return &f;
    }
  }
  return nullptr;
}

}  // namespace

cloud::PointCloud read_pcd(const std::string& path) {
  const PcdHeader header = check_pcd(path);
  cloud::PointCloud out;
  if (header.points == 0) return out;
  // PCL reports problems on its console as well as by return code; ours are complete messages.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PCLPointCloud2 c;
  try {
    if (pcl::io::loadPCDFile(path, c) < 0) throw FileError(path, "PCL could not parse the PCD file");
  } catch (const pcl::PCLException& e) {
    throw FileError(path, std::string("PCL could not parse the PCD file: ") + e.what());
  }
  const std::size_t n = static_cast<std::size_t>(c.width) * c.height;
  if (c.data.size() < n * c.point_step) throw FileError(path, "PCD data shorter than its header says");
  const auto checked = [&](const pcl::PCLPointField* f) {
    if (f != nullptr && (datatype_size(f->datatype) == 0 || f->offset + datatype_size(f->datatype) > c.point_step)) {
      throw FileError(path, "PCD field '" + f->name + "' lies outside the point record");
    }
    return f;
  };
  const pcl::PCLPointField* fx = checked(find_field(c, {"x"}));
  const pcl::PCLPointField* fy = checked(find_field(c, {"y"}));
  const pcl::PCLPointField* fz = checked(find_field(c, {"z"}));
  const pcl::PCLPointField* fi = checked(find_field(c, {"intensity"}));
  const pcl::PCLPointField* fr = checked(find_field(c, {"ring"}));
  const pcl::PCLPointField* ft = checked(find_field(c, {"t", "time"}));
  if (fx == nullptr || fy == nullptr || fz == nullptr) throw FileError(path, "PCD has no x, y, z fields");
  out.points.resize(n);
  if (fi) out.intensities.resize(n);
  if (fr) out.rings.resize(n);
  if (ft) out.times.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* rec = c.data.data() + i * c.point_step;
    out.points[i] = {field_value(rec + fx->offset, fx->datatype), field_value(rec + fy->offset, fy->datatype),
                     field_value(rec + fz->offset, fz->datatype)};
    if (fi) out.intensities[i] = static_cast<float>(field_value(rec + fi->offset, fi->datatype));
    if (ft) out.times[i] = static_cast<float>(field_value(rec + ft->offset, ft->datatype));
    if (fr) {
      const double r = field_value(rec + fr->offset, fr->datatype);
      if (!(r >= 0.0 && r <= 65535.0) || r != std::floor(r)) {
        throw FileError(path, "point " + std::to_string(i) + ": ring value " + std::to_string(r) +
                                  " is not an integer in [0, 65535]");
      }
      out.rings[i] = static_cast<std::uint16_t>(r);
    }
  }
  return out;
}

void write_pcd(const std::string& path, const cloud::PointCloud& cloud) {
  cloud.check_consistent(path);
  pcl::PCLPointCloud2 c;
  std::uint32_t offset = 0;
  const auto add = [&](const char* name, std::uint8_t datatype, std::uint32_t size) {
    pcl::PCLPointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = datatype;
    f.count = 1;
    c.fields.push_back(f);
    offset += size;
  };
  add("x", pcl::PCLPointField::FLOAT32, 4);
  add("y", pcl::PCLPointField::FLOAT32, 4);
  add("z", pcl::PCLPointField::FLOAT32, 4);
  const std::uint32_t intensity_at = offset;
  if (cloud.has_intensity()) add("intensity", pcl::PCLPointField::FLOAT32, 4);
  const std::uint32_t ring_at = offset;
  if (cloud.has_ring()) add("ring", pcl::PCLPointField::UINT16, 2);
  const std::uint32_t time_at = offset;
  if (cloud.has_time()) add("t", pcl::PCLPointField::FLOAT32, 4);
  c.point_step = offset;
  c.width = static_cast<std::uint32_t>(cloud.size());
  c.height = 1;
  c.row_step = c.point_step * c.width;
  c.is_dense = true;
  c.data.resize(static_cast<std::size_t>(c.row_step));
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::uint8_t* rec = c.data.data() + i * c.point_step;
    for (int a = 0; a < 3; ++a) {
      const float v = static_cast<float>(cloud.points[i][a]);
      c.is_dense = c.is_dense && std::isfinite(v);
      std::memcpy(rec + 4 * a, &v, 4);
    }
    if (cloud.has_intensity()) std::memcpy(rec + intensity_at, &cloud.intensities[i], 4);
    if (cloud.has_ring()) std::memcpy(rec + ring_at, &cloud.rings[i], 2);
    if (cloud.has_time()) std::memcpy(rec + time_at, &cloud.times[i], 4);
  }
  if (cloud.empty()) {
    // PCL refuses to write an empty cloud; an empty result (no keypoints) is still a valid file.
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw FileError(path, "cannot open file for writing");
    out << pcl::PCDWriter().generateHeaderBinary(c, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity());
    if (!out) throw FileError(path, "write error");
    return;
  }
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  try {
    if (pcl::io::savePCDFile(path, c, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), true) < 0) {
      throw FileError(path, "cannot write PCD file");
    }
  } catch (const pcl::PCLException& e) {
    throw FileError(path, std::string("cannot write PCD file: ") + e.what());
  }
}

}  // namespace fednav::io
