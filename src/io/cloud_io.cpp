#include <fednav/cloud/filters.hpp>
#include <fednav/core/error.hpp>
#include <fednav/io/cloud_io.hpp>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace fednav::io {
namespace {

static_assert(std::endian::native == std::endian::little, "cloud .bin and binary PLY I/O assume a little-endian host");

std::string read_binary_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw FileError(path, "read error");
  return std::move(buffer).str();
}

void write_binary_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw FileError(path, "cannot open file for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw FileError(path, "write error");
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

float load_float(const char* p) {
  float v = 0.f;
  std::memcpy(&v, p, sizeof v);
  return v;
}

void append_float(std::string& out, float v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  out.append(b, sizeof v);
}

/// fednav rings and times are plausible when rings are small non-negative integers and times short.
bool plausible_fednav(const std::string& bytes) {
  const std::size_t n = bytes.size() / 24;
  for (std::size_t i = 0; i < n; ++i) {
    const float ring = load_float(bytes.data() + 24 * i + 16);
    const float t = load_float(bytes.data() + 24 * i + 20);
    if (!(ring >= 0.f && ring < 4096.f && ring == std::floor(ring))) return false;
    if (!(std::fabs(t) <= 3600.f)) return false;
  }
  return true;
}

CloudFormat resolve_format(const std::string& path, const std::string* bytes) {
  const std::string ext = lower_extension(path);
  if (ext == ".pcd") return CloudFormat::pcd;
  if (ext == ".ply") return CloudFormat::ply;
  if (ext == ".bin") {
    if (bytes == nullptr) return CloudFormat::fednav_bin;
    if (std::filesystem::path(path).parent_path().filename() == "velodyne") return CloudFormat::kitti_bin;
    const bool by16 = bytes->size() % 16 == 0;
    const bool by24 = bytes->size() % 24 == 0;
    if (by16 && !by24) return CloudFormat::kitti_bin;
    if (by24 && !by16) return CloudFormat::fednav_bin;
    if (by16 && by24) return plausible_fednav(*bytes) ? CloudFormat::fednav_bin : CloudFormat::kitti_bin;
    throw FileError(path, "size " + std::to_string(bytes->size()) +
                              " bytes is a multiple of neither 16 (KITTI .bin) nor 24 (fednav .bin): truncated?");
  }
  throw FileError(path, "unknown cloud file extension '" + ext + "' (expected .pcd, .ply or .bin)");
}

// ---------------------------------------------------------------------------------------------
// PLY

enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8:
    case PlyType::u8:
      return 1;
    case PlyType::i16:
    case PlyType::u16:
      return 2;
    case PlyType::i32:
    case PlyType::u32:
    case PlyType::f32:
      return 4;
    case PlyType::f64:
      return 8;
  }
  return 0;
}

bool ply_type(const std::string& name, PlyType& t) {
  static const std::pair<const char*, PlyType> table[] = {
      {"char", PlyType::i8},   {"int8", PlyType::i8},     {"uchar", PlyType::u8},   {"uint8", PlyType::u8},
      {"short", PlyType::i16}, {"int16", PlyType::i16},   {"ushort", PlyType::u16}, {"uint16", PlyType::u16},
      {"int", PlyType::i32},   {"int32", PlyType::i32},   {"uint", PlyType::u32},   {"uint32", PlyType::u32},
      {"float", PlyType::f32}, {"float32", PlyType::f32}, {"double", PlyType::f64}, {"float64", PlyType::f64}};
  for (const auto& [n, v] : table) {
    if (name == n) {
      t = v;
      return true;
    }
  }
  return false;
}

double ply_value(const char* p, PlyType t, bool swap) {
  char b[8];
  const std::size_t n = ply_size(t);
  std::memcpy(b, p, n);
  if (swap) std::reverse(b, b + n);
  switch (t) {
    case PlyType::i8:
      return static_cast<double>(static_cast<std::int8_t>(b[0]));
    case PlyType::u8:
      return static_cast<double>(static_cast<std::uint8_t>(b[0]));
    case PlyType::i16: {
      std::int16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case PlyType::u16: {
      std::uint16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case PlyType::i32: {
      std::int32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case PlyType::u32: {
      std::uint32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case PlyType::f32: {
      float v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case PlyType::f64: {
      double v;
      std::memcpy(&v, b, 8);
      return v;
    }
  }
  return 0.0;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::f32;
  bool is_list = false;
  PlyType count_type = PlyType::u8;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class Attribute { none, x, y, z, intensity, ring, time };

Attribute attribute_of(const std::string& name) {
  if (name == "x") return Attribute::x;
  if (name == "y") return Attribute::y;
  if (name == "z") return Attribute::z;
  if (name == "intensity" || name == "scalar_intensity") return Attribute::intensity;
  if (name == "ring") return Attribute::ring;
  if (name == "t" || name == "time") return Attribute::time;
  return Attribute::none;
}

std::uint16_t ring_from(double v, const std::string& source) {
  if (!(v >= 0.0 && v <= 65535.0) || v != std::floor(v)) {
    throw FileError(source, "ring value " + std::to_string(v) + " is not an integer in [0, 65535]");
  }
  return static_cast<std::uint16_t>(v);
}

/// Collects one point's attributes in file order.
struct PointSink {
  cloud::PointCloud& cloud;
  bool intensity, ring, time;
  const std::string& source;
  void add(const double (&values)[7]) {
    cloud.points.emplace_back(values[1], values[2], values[3]);
    if (intensity) cloud.intensities.push_back(static_cast<float>(values[4]));
    if (ring) cloud.rings.push_back(ring_from(values[5], source));
    if (time) cloud.times.push_back(static_cast<float>(values[6]));
  }
};

/// The bytes of a PLY file and the read position: lines for the header and ASCII records, raw
/// bytes for binary ones.
struct PlyReader {
  const std::string& bytes;
  const std::string& source;
  std::size_t pos = 0;
  std::size_t data_line = 0;  ///< ASCII records read so far (for messages)

  bool next_line(std::string& line) {
    if (pos >= bytes.size()) return false;
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    line = bytes.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = end + 1;
    return true;
  }
  [[nodiscard]] std::size_t left() const { return bytes.size() - std::min(pos, bytes.size()); }
};

struct PlyHeader {
  std::string format;
  std::vector<PlyElement> elements;
};

/// A "property TYPE NAME" or "property list COUNT_TYPE ITEM_TYPE NAME" line, after the key.
PlyProperty read_property(std::istringstream& ls, const std::string& line, const std::string& source) {
  PlyProperty p;
  std::string type;
  ls >> type;
  if (type == "list") {
    std::string count_type, item_type;
    ls >> count_type >> item_type >> p.name;
    p.is_list = true;
    if (!ply_type(count_type, p.count_type) || !ply_type(item_type, p.type)) {
      throw FileError(source, "bad PLY list property '" + line + "'");
    }
  } else {
    ls >> p.name;
    if (!ply_type(type, p.type)) throw FileError(source, "unknown PLY property type '" + type + "'");
  }
  return p;
}

/// The header from "ply" to end_header: the format and the elements with their properties.
PlyHeader read_ply_header(PlyReader& r) {
  std::string line;
  if (!r.next_line(line) || line != "ply") throw FileError(r.source, "not a PLY file (first line is not 'ply')");
  PlyHeader h;
  bool ended = false;
  while (!ended && r.next_line(line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "format") {
      ls >> h.format;
    } else if (key == "element") {
      PlyElement e;
      long long count = -1;
      ls >> e.name >> count;
      if (!ls || count < 0) throw FileError(r.source, "bad PLY element line '" + line + "'");
      e.count = static_cast<std::size_t>(count);
      h.elements.push_back(e);
    } else if (key == "property") {
      if (h.elements.empty()) throw FileError(r.source, "PLY property before any element");
      h.elements.back().properties.push_back(read_property(ls, line, r.source));
    } else if (key == "end_header") {
      ended = true;
    } else if (key != "comment" && key != "obj_info" && !key.empty()) {
      throw FileError(r.source, "unknown PLY header line '" + line + "'");
    }
  }
  if (!ended) throw FileError(r.source, "PLY header has no end_header (truncated?)");
  return h;
}

/// What each property of an element is (Attribute::none for all but the vertex's scalars), and
/// which attributes occur.
struct ElementRoles {
  std::vector<Attribute> roles;
  bool has[7] = {};
};

ElementRoles roles_of(const PlyElement& e, bool is_vertex) {
  ElementRoles out;
  for (const PlyProperty& p : e.properties) {
    const Attribute a = is_vertex && !p.is_list ? attribute_of(p.name) : Attribute::none;
    out.roles.push_back(a);
    out.has[static_cast<int>(a)] = true;
  }
  return out;
}

/// One ASCII record into `values` (by role); records of other elements are skipped.
void read_ascii_record(PlyReader& r, const PlyElement& e, const std::vector<Attribute>& roles, bool is_vertex,
                       double (&values)[7]) {
  std::string line;
  if (!r.next_line(line)) throw FileError(r.source, "PLY data truncated in element '" + e.name + "'");
  ++r.data_line;
  if (!is_vertex) return;
  const char* p = line.data();
  const char* end = line.data() + line.size();
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
    double v = 0.0;
    const auto [next, ec] = std::from_chars(p, end, v);
    if (ec != std::errc()) {
      throw ParseError(r.source, r.data_line, "expected " + std::to_string(e.properties.size()) + " numbers");
    }
    p = next;
    if (e.properties[k].is_list) throw FileError(r.source, "PLY list properties in vertex are not supported");
    values[static_cast<int>(roles[k])] = v;
  }
}

/// Record i of a binary element into `values` (by role; list properties are skipped over).
void read_binary_record(PlyReader& r, const PlyElement& e, const std::vector<Attribute>& roles, bool swap,
                        std::size_t i, double (&values)[7]) {
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    const PlyProperty& prop = e.properties[k];
    std::size_t n = 1;
    if (prop.is_list) {
      const std::size_t cs = ply_size(prop.count_type);
      if (r.left() < cs) throw FileError(r.source, "PLY data truncated");
      const double c = ply_value(r.bytes.data() + r.pos, prop.count_type, swap);
      if (!(c >= 0.0 && c <= 1e6)) throw FileError(r.source, "PLY list length " + std::to_string(c) + " out of range");
      n = static_cast<std::size_t>(c);
      r.pos += cs;
    }
    const std::size_t need = n * ply_size(prop.type);
    if (r.left() < need) {
      throw FileError(r.source, "PLY data truncated in element '" + e.name + "' (" + std::to_string(i) + " of " +
                                    std::to_string(e.count) + " read)");
    }
    if (!prop.is_list) values[static_cast<int>(roles[k])] = ply_value(r.bytes.data() + r.pos, prop.type, swap);
    r.pos += need;
  }
}

/// Reads (vertex) or skips (any other element) the records of `e`; vertices go to `cloud`.
void read_element(PlyReader& r, const PlyElement& e, bool ascii, bool swap, cloud::PointCloud& cloud) {
  const bool is_vertex = e.name == "vertex";
  const ElementRoles roles = roles_of(e, is_vertex);
  if (is_vertex && (!roles.has[1] || !roles.has[2] || !roles.has[3])) {
    throw FileError(r.source, "PLY vertex element lacks x, y or z");
  }
  // A binary record without properties takes no bytes: nothing to read, however many there are.
  if (!ascii && e.properties.empty()) return;
  // Every other record takes at least one byte (a value, a list length, or an ASCII line), so a
  // count larger than the bytes left is a lie, refused before looping over it.
  if (e.count > r.left()) {
    throw FileError(r.source,
                    "PLY declares " + std::to_string(e.count) + " '" + e.name + "' records, more than the file holds");
  }
  if (is_vertex) cloud.points.reserve(e.count);
  PointSink sink{cloud, roles.has[4], roles.has[5], roles.has[6], r.source};
  for (std::size_t i = 0; i < e.count; ++i) {
    double values[7] = {};
    if (ascii) {
      read_ascii_record(r, e, roles.roles, is_vertex, values);
    } else {
      read_binary_record(r, e, roles.roles, swap, i, values);
    }
    if (is_vertex) sink.add(values);
  }
}

}  // namespace

const char* to_string(CloudFormat format) {
  switch (format) {
    case CloudFormat::automatic:
      return "automatic";
    case CloudFormat::pcd:
      return "pcd";
    case CloudFormat::ply:
      return "ply";
    case CloudFormat::kitti_bin:
      return "kitti-bin";
    case CloudFormat::fednav_bin:
      return "fednav-bin";
  }
  return "unknown";
}

cloud::PointCloud parse_ply(const std::string& bytes, const std::string& source) {
  PlyReader r{bytes, source};
  const PlyHeader header = read_ply_header(r);
  const bool ascii = header.format == "ascii";
  const bool swap = header.format == "binary_big_endian";
  if (!ascii && !swap && header.format != "binary_little_endian")
    throw FileError(source, "unknown PLY format '" + header.format + "'");
  cloud::PointCloud cloud;
  for (const PlyElement& e : header.elements) {
    read_element(r, e, ascii, swap, cloud);
    if (e.name == "vertex") return cloud;  // elements after the vertices are not needed
  }
  throw FileError(source, "PLY has no vertex element");
}

std::string format_ply(const cloud::PointCloud& cloud) {
  cloud.check_consistent("format_ply");
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by fednav\nelement vertex " +
                    std::to_string(cloud.size()) + "\nproperty float x\nproperty float y\nproperty float z\n";
  if (cloud.has_intensity()) out += "property float intensity\n";
  if (cloud.has_ring()) out += "property ushort ring\n";
  if (cloud.has_time()) out += "property float t\n";
  out += "end_header\n";
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (int a = 0; a < 3; ++a) append_float(out, static_cast<float>(cloud.points[i][a]));
    if (cloud.has_intensity()) append_float(out, cloud.intensities[i]);
    if (cloud.has_ring()) {
      char b[2];
      std::memcpy(b, &cloud.rings[i], 2);
      out.append(b, 2);
    }
    if (cloud.has_time()) append_float(out, cloud.times[i]);
  }
  return out;
}

cloud::PointCloud parse_kitti_bin(const std::string& bytes, const std::string& source) {
  if (bytes.size() % 16 != 0) {
    throw FileError(source,
                    "KITTI .bin size " + std::to_string(bytes.size()) + " bytes is not a multiple of 16 (truncated?)");
  }
  cloud::PointCloud cloud;
  const std::size_t n = bytes.size() / 16;
  cloud.points.reserve(n);
  cloud.intensities.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const char* p = bytes.data() + 16 * i;
    cloud.points.emplace_back(load_float(p), load_float(p + 4), load_float(p + 8));
    cloud.intensities.push_back(load_float(p + 12));
  }
  return cloud;
}

cloud::PointCloud parse_fednav_bin(const std::string& bytes, const std::string& source) {
  if (bytes.size() % 24 != 0) {
    throw FileError(source,
                    "fednav .bin size " + std::to_string(bytes.size()) + " bytes is not a multiple of 24 (truncated?)");
  }
  cloud::PointCloud cloud;
  const std::size_t n = bytes.size() / 24;
  cloud.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const char* p = bytes.data() + 24 * i;
    cloud.points.emplace_back(load_float(p), load_float(p + 4), load_float(p + 8));
    cloud.intensities.push_back(load_float(p + 12));
    cloud.rings.push_back(ring_from(load_float(p + 16), source));
    cloud.times.push_back(load_float(p + 20));
  }
  return cloud;
}

std::string format_fednav_bin(const cloud::PointCloud& cloud) {
  cloud.check_consistent("format_fednav_bin");
  std::string out;
  out.reserve(cloud.size() * 24);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (int a = 0; a < 3; ++a) append_float(out, static_cast<float>(cloud.points[i][a]));
    append_float(out, cloud.has_intensity() ? cloud.intensities[i] : 0.f);
    append_float(out, cloud.has_ring() ? static_cast<float>(cloud.rings[i]) : 0.f);
    append_float(out, cloud.has_time() ? cloud.times[i] : 0.f);
  }
  return out;
}

CloudReadResult read_cloud_file(const std::string& path, CloudFormat format) {
  CloudReadResult result;
  if (format == CloudFormat::pcd || (format == CloudFormat::automatic && lower_extension(path) == ".pcd")) {
    result.cloud = read_pcd(path);
    result.format = CloudFormat::pcd;
  } else {
    if (format == CloudFormat::automatic)
      (void)resolve_format(path, nullptr);  // unknown extension: refuse before reading
    const std::string bytes = read_binary_file(path);
    if (bytes.empty()) throw FileError(path, "empty file");
    result.format = format == CloudFormat::automatic ? resolve_format(path, &bytes) : format;
    switch (result.format) {
      case CloudFormat::ply:
        result.cloud = parse_ply(bytes, path);
        break;
      case CloudFormat::kitti_bin:
        result.cloud = parse_kitti_bin(bytes, path);
        break;
      case CloudFormat::fednav_bin:
        result.cloud = parse_fednav_bin(bytes, path);
        break;
      default:
        throw FileError(path, "no reader for this format");
    }
  }
  const std::size_t total = result.cloud.size();
  if (total == 0) throw FileError(path, "cloud has no points");
  result.cloud = cloud::remove_non_finite(result.cloud);
  result.dropped_non_finite = total - result.cloud.size();
  if (result.cloud.empty()) throw FileError(path, "all " + std::to_string(total) + " points are NaN or infinite");
  return result;
}

cloud::PointCloud read_cloud(const std::string& path, CloudFormat format) {
  return read_cloud_file(path, format).cloud;
}

void write_cloud(const std::string& path, const cloud::PointCloud& cloud, CloudFormat format) {
  if (format == CloudFormat::automatic) format = resolve_format(path, nullptr);
  switch (format) {
    case CloudFormat::pcd:
      write_pcd(path, cloud);
      return;
    case CloudFormat::ply:
      write_binary_file(path, format_ply(cloud));
      return;
    case CloudFormat::fednav_bin:
      write_binary_file(path, format_fednav_bin(cloud));
      return;
    default:
      throw FileError(path, std::string("writing ") + to_string(format) + " files is not supported");
  }
}

}  // namespace fednav::io
