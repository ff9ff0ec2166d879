// PLY meshes (ASCII and binary little-endian), read by hand: the header is parsed into elements and
// typed properties, then the body is read element by element; only vertex x, y, z and the face
// index lists are kept, other properties and elements are skipped by their declared types.
#include <fednav/core/error.hpp>
#include <fednav/sim/mesh_io.hpp>

#include <fmt/format.h>

#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>

namespace fednav::sim {
namespace {

enum class Scalar { i8, u8, i16, u16, i32, u32, f32, f64 };

std::optional<Scalar> scalar_type(const std::string& name) {
  if (name == "char" || name == "int8") return Scalar::i8;
  if (name == "uchar" || name == "uint8") return Scalar::u8;
  if (name == "short" || name == "int16") return Scalar::i16;
  if (name == "ushort" || name == "uint16") return Scalar::u16;
  if (name == "int" || name == "int32") return Scalar::i32;
  if (name == "uint" || name == "uint32") return Scalar::u32;
  if (name == "float" || name == "float32") return Scalar::f32;
  if (name == "double" || name == "float64") return Scalar::f64;
  return std::nullopt;
}

std::size_t scalar_size(Scalar s) {
  switch (s) {
    case Scalar::i8:
    case Scalar::u8:
      return 1;
    case Scalar::i16:
    case Scalar::u16:
      return 2;
    case Scalar::i32:
    case Scalar::u32:
    case Scalar::f32:
      return 4;
    case Scalar::f64:
      return 8;
  }
  return 0;
}

bool is_integer(Scalar s) { return s != Scalar::f32 && s != Scalar::f64; }

struct Property {
  std::string name;
  bool is_list = false;
  Scalar count_type = Scalar::u8;  // lists only
  Scalar type = Scalar::f32;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

// Values of the body, one at a time, in ASCII or binary little-endian.
class Body {
 public:
  Body(const std::string& path, const std::string& data, std::size_t start, std::size_t line, bool binary)
      : path_(path), data_(data), pos_(start), line_(line), binary_(binary) {}

  // The next value of type `s`; `what` names it in errors ("vertex 3").
  double next(Scalar s, const std::string& what) { return binary_ ? next_binary(s, what) : next_ascii(s, what); }

  [[nodiscard]] std::size_t remaining() const { return data_.size() - pos_; }

  // Throws when anything but white space follows the last element.
  void expect_end() {
    if (!binary_) skip_space();
    if (pos_ < data_.size())
      throw FileError(path_, fmt::format("unexpected data after the last element (byte {})", pos_));
  }

 private:
  void skip_space() {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_])) != 0) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  double next_ascii(Scalar s, const std::string& what) {
    skip_space();
    if (pos_ >= data_.size()) throw FileError(path_, "truncated: the file ends inside " + what);
    std::size_t end = pos_;
    while (end < data_.size() && std::isspace(static_cast<unsigned char>(data_[end])) == 0) ++end;
    const std::string token = data_.substr(pos_, end - pos_);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec != std::errc() || ptr != token.data() + token.size()) {
      throw ParseError(path_, line_, what + ": expected a number, got '" + token + "'");
    }
    if (is_integer(s) && v != std::floor(v))
      throw ParseError(path_, line_, what + ": expected an integer, got '" + token + "'");
    pos_ = end;
    return v;
  }

  template <class T>
  T raw() {
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    if constexpr (std::endian::native == std::endian::big && sizeof(T) > 1) {
      auto* b = reinterpret_cast<unsigned char*>(&v);
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    pos_ += sizeof(T);
    return v;
  }

  double next_binary(Scalar s, const std::string& what) {
    if (remaining() < scalar_size(s)) throw FileError(path_, "truncated: the file ends inside " + what);
    switch (s) {
      case Scalar::i8:
        return raw<std::int8_t>();
      case Scalar::u8:
        return raw<std::uint8_t>();
      case Scalar::i16:
        return raw<std::int16_t>();
      case Scalar::u16:
        return raw<std::uint16_t>();
      case Scalar::i32:
        return raw<std::int32_t>();
      case Scalar::u32:
        return raw<std::uint32_t>();
      case Scalar::f32:
        return raw<float>();
      case Scalar::f64:
        return raw<double>();
    }
    return 0.0;
  }

  const std::string& path_;
  const std::string& data_;
  std::size_t pos_;
  std::size_t line_;
  bool binary_;
};

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open the mesh file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Parses the header; returns the elements, the byte offset of the body, its first line and format.
struct Header {
  std::vector<Element> elements;
  std::size_t body = 0;
  std::size_t body_line = 0;
  bool binary = false;
};

// "format ascii|binary_little_endian VERSION", after the key: whether the body is binary.
bool read_format(std::istringstream& words, const std::string& path, std::size_t line) {
  std::string format, version;
  words >> format >> version;
  if (format == "ascii") return false;
  if (format == "binary_little_endian") return true;
  if (format == "binary_big_endian")
    throw ParseError(path, line, "big-endian PLY is not supported (convert it to little-endian or ASCII)");
  throw ParseError(path, line, "unknown PLY format '" + format + "'");
}

// "element NAME COUNT", after the key; `file_size` bounds the count.
Element read_element(std::istringstream& words, const std::string& text, const std::string& path, std::size_t line,
                     std::size_t file_size) {
  Element e;
  std::string count;
  words >> e.name >> count;
  std::uint64_t n = 0;
  const auto [ptr, ec] = std::from_chars(count.data(), count.data() + count.size(), n);
  if (e.name.empty() || ec != std::errc() || ptr != count.data() + count.size()) {
    throw ParseError(path, line, "malformed element line '" + text + "'");
  }
  // Every element takes at least one byte (or character), so a larger count is a truncated file.
  if (n > file_size)
    throw ParseError(path, line, fmt::format("element '{}' claims {} items, more than the file can hold", e.name, n));
  e.count = static_cast<std::size_t>(n);
  return e;
}

// "property TYPE NAME" or "property list COUNT_TYPE ITEM_TYPE NAME", after the key.
Property read_property(std::istringstream& words, const std::string& text, const std::string& path, std::size_t line) {
  Property p;
  std::string type;
  words >> type;
  if (type == "list") {
    std::string count_type, item_type;
    words >> count_type >> item_type >> p.name;
    const auto c = scalar_type(count_type), t = scalar_type(item_type);
    if (!c || !t || !is_integer(*c)) throw ParseError(path, line, "malformed list property '" + text + "'");
    p.is_list = true;
    p.count_type = *c;
    p.type = *t;
  } else {
    const auto t = scalar_type(type);
    words >> p.name;
    if (!t) throw ParseError(path, line, "unknown property type '" + type + "'");
    p.type = *t;
  }
  if (p.name.empty()) throw ParseError(path, line, "property without a name");
  return p;
}

Header parse_header(const std::string& path, const std::string& data) {
  Header h;
  std::size_t pos = 0, line = 0;
  bool has_format = false;
  for (;;) {
    const std::size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) throw FileError(path, "truncated PLY header (no 'end_header')");
    std::string text = data.substr(pos, eol - pos);
    if (!text.empty() && text.back() == '\r') text.pop_back();
    pos = eol + 1;
    ++line;
    std::istringstream words(text);
    std::string word;
    words >> word;
    if (line == 1) {
      if (word != "ply") throw FileError(path, "not a PLY file (the first line is not 'ply')");
      continue;
    }
    if (word == "end_header") break;
    if (word.empty() || word == "comment" || word == "obj_info") continue;
    if (word == "format") {
      h.binary = read_format(words, path, line);
      has_format = true;
    } else if (word == "element") {
      h.elements.push_back(read_element(words, text, path, line, data.size()));
    } else if (word == "property") {
      if (h.elements.empty()) throw ParseError(path, line, "property before any element");
      h.elements.back().properties.push_back(read_property(words, text, path, line));
    } else {
      throw ParseError(path, line, "unknown PLY header line '" + text + "'");
    }
  }
  if (!has_format) throw FileError(path, "PLY header without a 'format' line");
  h.body = pos;
  h.body_line = line + 1;
  return h;
}

// Which properties of an element the mesh keeps: a vertex's x, y, z, a face's index list (-1: none).
struct Roles {
  bool is_vertex = false, is_face = false;
  int ix = -1, iy = -1, iz = -1, iindices = -1;
};

Roles roles_of(const Element& e, const std::string& path) {
  Roles r;
  r.is_vertex = e.name == "vertex";
  r.is_face = e.name == "face";
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    const Property& p = e.properties[k];
    const int i = static_cast<int>(k);
    if (r.is_vertex && !p.is_list && p.name == "x") r.ix = i;
    if (r.is_vertex && !p.is_list && p.name == "y") r.iy = i;
    if (r.is_vertex && !p.is_list && p.name == "z") r.iz = i;
    if (r.is_face && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) r.iindices = i;
  }
  if (r.is_vertex && (r.ix < 0 || r.iy < 0 || r.iz < 0))
    throw FileError(path, "element 'vertex' lacks an x, y or z property");
  if (r.is_face && r.iindices < 0) throw FileError(path, "element 'face' lacks a 'vertex_indices' list");
  return r;
}

// One list property of item `what`; when it is the face's index list, its polygon is added to the
// mesh as a triangle fan (of polygon `item`). `corners` is scratch.
void read_list(Body& body, const Property& prop, bool is_indices, const std::string& what, std::size_t item,
               const std::string& path, std::vector<std::uint32_t>& corners, TriangleMesh& mesh) {
  const double count = body.next(prop.count_type, what);
  if (count < 0) throw FileError(path, what + ": negative list length");
  corners.clear();
  for (std::size_t c = 0; c < static_cast<std::size_t>(count); ++c) {
    const double index = body.next(prop.type, what);
    if (!is_indices) continue;
    if (index < 0 || index > 4294967295.0)
      throw FileError(path, fmt::format("{}: vertex index {} out of range", what, index));
    corners.push_back(static_cast<std::uint32_t>(index));
  }
  if (!is_indices) return;
  if (corners.size() < 3)
    throw FileError(path, fmt::format("{} has {} corners (at least 3 needed)", what, corners.size()));
  for (std::size_t c = 1; c + 1 < corners.size(); ++c) {
    mesh.triangles.push_back({corners[0], corners[c], corners[c + 1]});
    mesh.triangle_polygon.push_back(static_cast<std::uint32_t>(item));
  }
}

// Item `item` of element `e`: a vertex is added to the mesh, a face's polygon too.
void read_item(Body& body, const Element& e, const Roles& r, std::size_t item, const std::string& path,
               std::vector<std::uint32_t>& corners, TriangleMesh& mesh) {
  const std::string what = fmt::format("{} {}", e.name, item);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < e.properties.size(); ++k) {
    const Property& prop = e.properties[k];
    const int i = static_cast<int>(k);
    if (prop.is_list) {
      read_list(body, prop, i == r.iindices, what, item, path, corners, mesh);
      continue;
    }
    const double v = body.next(prop.type, what);
    if (i == r.ix) p.x() = v;
    if (i == r.iy) p.y() = v;
    if (i == r.iz) p.z() = v;
  }
  if (r.is_vertex) {
    if (!p.allFinite()) throw FileError(path, what + " has a non-finite coordinate");
    mesh.vertices.push_back(p);
  }
}

// Every triangle's corners index a vertex of the file.
void check_indices(const TriangleMesh& mesh, const std::string& path) {
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (std::uint32_t index : mesh.triangles[t]) {
      if (index >= mesh.vertices.size()) {
        throw FileError(path, fmt::format("face {}: vertex index {} out of range (the file has {} vertices)",
                                          mesh.triangle_polygon[t], index, mesh.vertices.size()));
      }
    }
  }
}

}  // namespace

TriangleMesh read_ply(const std::string& path) {
  const std::string data = read_all(path);
  const Header h = parse_header(path, data);
  Body body(path, data, h.body, h.body_line, h.binary);
  TriangleMesh mesh;
  bool has_vertices = false, has_faces = false;
  std::vector<std::uint32_t> corners;
  for (const Element& e : h.elements) {
    const Roles r = roles_of(e, path);
    has_vertices |= r.is_vertex;
    has_faces |= r.is_face;
    for (std::size_t item = 0; item < e.count; ++item) read_item(body, e, r, item, path, corners, mesh);
  }
  body.expect_end();
  if (!has_vertices) throw FileError(path, "no 'vertex' element");
  if (!has_faces || mesh.triangles.empty()) throw FileError(path, "the mesh has no faces");
  check_indices(mesh, path);
  return mesh;
}

}  // namespace fednav::sim
