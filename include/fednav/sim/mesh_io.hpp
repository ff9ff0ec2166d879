#pragma once
/// @file
/// Triangle meshes for worlds, read from PLY (ASCII or binary little-endian: a `vertex` element
/// with float/double x, y, z and a `face` element with a `vertex_indices` / `vertex_index` list)
/// or Wavefront OBJ (`v` and `f` lines; `vt`, `vn`, groups, materials and smoothing are ignored).
/// Polygons are fan-triangulated. Bad input — a missing or truncated file, an index out of range,
/// a non-finite coordinate, a face of fewer than 3 corners, a mesh without faces — is a
/// FileError / ParseError naming the file and the element or line.

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fednav::sim {

/// An indexed triangle mesh, in the file's own units and frame.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::uint32_t> triangle_polygon;  ///< the file's face (0-based) each triangle came from
};

/// Reads a PLY file.
[[nodiscard]] TriangleMesh read_ply(const std::string& path);
/// Reads an OBJ file.
[[nodiscard]] TriangleMesh read_obj(const std::string& path);
/// Reads a PLY or OBJ file, chosen by the extension (case-insensitive).
[[nodiscard]] TriangleMesh read_mesh(const std::string& path);

}  // namespace fednav::sim
