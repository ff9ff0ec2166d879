#pragma once
// Synthetic structured scenes for registration tests: random samples on axis-aligned rectangles
// (walls, floors, box faces) with their exact normals.

#include <fednav/core/se3.hpp>

#include <Eigen/Core>

#include <cmath>
#include <random>
#include <vector>

namespace fednav::registration::test {

struct Scene {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
};

// An axis-aligned rectangle: `axis` is the fixed coordinate (0 x, 1 y, 2 z) at `level`, spanning
// [lo, hi] in the other two.
struct Rect {
  int axis;
  double level;
  Eigen::Vector2d lo, hi;
};

inline void sample(const Rect& r, double density, std::mt19937& rng, Scene& scene) {
  const Eigen::Vector2d size = r.hi - r.lo;
  const int n = static_cast<int>(std::round(size.x() * size.y() * density));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int a = (r.axis + 1) % 3, b = (r.axis + 2) % 3;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p;
    p[r.axis] = r.level;
    p[a] = r.lo.x() + u(rng) * size.x();
    p[b] = r.lo.y() + u(rng) * size.y();
    scene.points.push_back(p);
    scene.normals.push_back(Eigen::Vector3d::Unit(r.axis));
  }
}

// The six faces of the box [lo, hi].
inline std::vector<Rect> box_faces(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  std::vector<Rect> faces;
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    const Eigen::Vector2d flo(lo[a], lo[b]), fhi(hi[a], hi[b]);
    faces.push_back({axis, lo[axis], flo, fhi});
    faces.push_back({axis, hi[axis], flo, fhi});
  }
  return faces;
}

inline Scene from_rects(const std::vector<Rect>& rects, double density, unsigned seed) {
  std::mt19937 rng(seed);
  Scene scene;
  for (const Rect& r : rects) sample(r, density, rng, scene);
  return scene;
}

// A 12 m x 8 m x 3 m room with three boxes of different sizes (corners everywhere, no symmetry).
inline Scene room_with_boxes(double density, unsigned seed) {
  std::vector<Rect> rects = box_faces({-6.0, -4.0, 0.0}, {6.0, 4.0, 3.0});
  for (const auto& box : {std::pair<Eigen::Vector3d, Eigen::Vector3d>{{-4.0, -3.0, 0.0}, {-2.5, -2.0, 1.2}},
                          std::pair<Eigen::Vector3d, Eigen::Vector3d>{{1.0, 1.5, 0.0}, {2.0, 3.5, 0.8}},
                          std::pair<Eigen::Vector3d, Eigen::Vector3d>{{3.0, -2.5, 0.0}, {3.6, -1.9, 2.0}}}) {
    for (const Rect& f : box_faces(box.first, box.second)) rects.push_back(f);
  }
  return from_rects(rects, density, seed);
}

// One 10 m x 10 m floor.
inline Scene single_plane(double density, unsigned seed) {
  return from_rects({{2, 0.0, {-5.0, -5.0}, {5.0, 5.0}}}, density, seed);
}

// A 30 m corridor along x, 2 m wide, 3 m high, with no features: translation along x is unobserved.
inline Scene featureless_corridor(double density, unsigned seed) {
  return from_rects({{1, -1.0, {0.0, -15.0}, {3.0, 15.0}},
                     {1, 1.0, {0.0, -15.0}, {3.0, 15.0}},
                     {2, 0.0, {-15.0, -1.0}, {15.0, 1.0}},
                     {2, 3.0, {-15.0, -1.0}, {15.0, 1.0}}},
                    density, seed);
}

inline Scene transformed(const Scene& s, const SE3& T) {
  Scene out = s;
  for (auto& p : out.points) p = T * p;
  for (auto& n : out.normals) n = T.rotation() * n;
  return out;
}

inline void add_noise(Scene& s, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  for (auto& p : s.points) p += Eigen::Vector3d(g(rng), g(rng), g(rng));
}

// Rotation error (deg) and translation error (m) between two poses.
inline double rotation_error_deg(const SE3& a, const SE3& b) {
  return (a.rotation().inverse() * b.rotation()).angle() * 180.0 / M_PI;
}
inline double translation_error(const SE3& a, const SE3& b) { return (a.translation() - b.translation()).norm(); }

}  // namespace fednav::registration::test
