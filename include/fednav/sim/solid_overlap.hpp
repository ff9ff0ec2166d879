#pragma once
/// @file
/// Interpenetration of world geometry. The world is split into convex parts — the vertical prisms
/// of walls, boxes, desk panels and cylinders, and single mesh triangles — tested pairwise with the
/// separating-axis theorem after a sweep over their bounding boxes. Touching (a poster on a wall,
/// walls meeting at a corner, neighbouring triangles of a mesh) is allowed; overlap deeper than a
/// tolerance is not.

#include <fednav/sim/world.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <vector>

namespace fednav::sim {

/// A convex part (a solid prism, or a flat triangle) with its separating-axis candidates.
struct ConvexPart {
  std::vector<Eigen::Vector3d> vertices;
  /// Unit normals of its faces; for a triangle its normal and its three in-plane edge normals
  /// (needed when two triangles are coplanar).
  std::vector<Eigen::Vector3d> face_axes;
  std::vector<Eigen::Vector3d> edges;  ///< unit edge directions
  Eigen::AlignedBox3d box;             ///< bounding box
  int object = -1;                     ///< the world object it belongs to (its index in `objects`)
  int mesh_face = -1;                  ///< the mesh face it came from; −1 for solids
};

/// The vertical prism over a footprint (convex, counter-clockwise corners).
[[nodiscard]] ConvexPart prism_part(const Footprint& footprint, int object);
/// One triangle of a mesh; the corners must not be collinear.
[[nodiscard]] ConvexPart triangle_part(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                       int object, int mesh_face);

/// How deep two parts overlap: the smallest overlap of their projections on the candidate
/// separating axes (face normals of both, cross products of their edges), m. ≤ 0 when they are
/// apart or only touch.
[[nodiscard]] double overlap_depth(const ConvexPart& a, const ConvexPart& b);

/// Two parts that interpenetrate.
struct Interpenetration {
  std::size_t first = 0;   ///< index into the parts, the one of the lower object
  std::size_t second = 0;  ///< index into the parts, the one of the higher object (or later face)
  double depth = 0.0;      ///< m, as overlap_depth
};

/// The interpenetration of lowest (higher object, lower object, faces) among all pairs overlapping
/// by more than `tolerance` m — the one reported first when objects are added in order — or
/// nothing. Solid parts of one object (a desk's top and panels) are not tested against each other;
/// triangles of one mesh are (self-intersection).
[[nodiscard]] std::optional<Interpenetration> find_interpenetration(const std::vector<ConvexPart>& parts,
                                                                    double tolerance = 1e-6);

}  // namespace fednav::sim
