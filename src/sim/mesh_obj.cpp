// Wavefront OBJ meshes: `v x y z [w]` and `f i j k ...` lines (corners as `i`, `i/t`, `i//n` or
// `i/t/n`, 1-based, negative = relative to the last vertex); statements about texture, normals,
// groups, materials and smoothing are ignored, anything else (free-form curves, surfaces) is refused
// rather than silently dropped. Also `read_mesh`, the choice by extension.
#include <fednav/core/error.hpp>
#include <fednav/sim/mesh_io.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace fednav::sim {
namespace {

double parse_number(const std::string& path, std::size_t line, const std::string& token) {
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
  if (ec != std::errc() || ptr != token.data() + token.size()) {
    throw ParseError(path, line, "expected a number, got '" + token + "'");
  }
  if (!std::isfinite(v)) throw ParseError(path, line, "non-finite coordinate '" + token + "'");
  return v;
}

// A face corner "i", "i/t", "i//n" or "i/t/n" → 0-based vertex index.
std::uint32_t parse_corner(const std::string& path, std::size_t line, const std::string& token, std::size_t vertices) {
  const std::string head = token.substr(0, token.find('/'));
  long long i = 0;
  const auto [ptr, ec] = std::from_chars(head.data(), head.data() + head.size(), i);
  if (ec != std::errc() || ptr != head.data() + head.size() || i == 0) {
    throw ParseError(path, line, "bad face corner '" + token + "' (expected a vertex number, 1-based)");
  }
  const long long n = static_cast<long long>(vertices);
  const long long index = i > 0 ? i - 1 : n + i;
  if (index < 0 || index >= n) {
    throw ParseError(path, line, fmt::format("vertex index {} out of range ({} vertices defined so far)", i, n));
  }
  return static_cast<std::uint32_t>(index);
}

}  // namespace

TriangleMesh read_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path, "cannot open the mesh file");
  static const std::set<std::string> ignored = {"vt", "vn", "vp", "g", "o", "s", "usemtl", "mtllib", "l", "p"};
  TriangleMesh mesh;
  std::string text;
  std::size_t line = 0;
  std::uint32_t polygon = 0;
  while (std::getline(in, text)) {
    ++line;
    if (const auto hash = text.find('#'); hash != std::string::npos) text.erase(hash);
    std::istringstream words(text);
    std::string keyword;
    if (!(words >> keyword)) continue;
    std::vector<std::string> args;
    for (std::string w; words >> w;) args.push_back(w);
    if (keyword == "v") {
      if (args.size() != 3 && args.size() != 4)
        throw ParseError(path, line, fmt::format("'v' needs 3 coordinates, got {}", args.size()));
      mesh.vertices.emplace_back(parse_number(path, line, args[0]), parse_number(path, line, args[1]),
                                 parse_number(path, line, args[2]));
    } else if (keyword == "f") {
      if (args.size() < 3)
        throw ParseError(path, line, fmt::format("a face needs at least 3 corners, got {}", args.size()));
      std::vector<std::uint32_t> corners;
      for (const auto& a : args) corners.push_back(parse_corner(path, line, a, mesh.vertices.size()));
      for (std::size_t c = 1; c + 1 < corners.size(); ++c) {
        mesh.triangles.push_back({corners[0], corners[c], corners[c + 1]});
        mesh.triangle_polygon.push_back(polygon);
      }
      ++polygon;
    } else if (!ignored.contains(keyword)) {
      throw ParseError(path, line, "unsupported OBJ statement '" + keyword + "' (only polygon meshes: v, f)");
    }
  }
  if (in.bad()) throw FileError(path, "read error");
  if (mesh.triangles.empty()) throw FileError(path, "the mesh has no faces");
  return mesh;
}

TriangleMesh read_mesh(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (!std::filesystem::exists(path)) throw FileError(path, "no such mesh file");
  if (ext == ".ply") return read_ply(path);
  if (ext == ".obj") return read_obj(path);
  throw FileError(path, "unknown mesh format '" + ext + "' (PLY or OBJ)");
}

}  // namespace fednav::sim
