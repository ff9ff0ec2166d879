#pragma once
// Analytic scenes for the odometry tests: the inside of a box-shaped room (or corridor) with
// box-shaped pillars, scanned by a 16-beam spinning LiDAR whose columns fire one after another
// during the sweep, from a pose given as a function of time (motion distortion included).

#include <fednav/core/se3.hpp>
#include <fednav/core/sensor_data.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

namespace fednav::test {

struct Scene {
  Eigen::AlignedBox3d room;                  // the walls, floor and ceiling: rays end on its inside
  std::vector<Eigen::AlignedBox3d> pillars;  // solid boxes inside the room
};

// Distance along the ray o + s d to the first surface, or infinity.
inline double cast(const Scene& scene, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::numeric_limits<double>::infinity();
  // Exit from the room: the nearest positive slab plane.
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) continue;
    const double plane = d[a] > 0 ? scene.room.max()[a] : scene.room.min()[a];
    const double s = (plane - o[a]) / d[a];
    if (s > 0) best = std::min(best, s);
  }
  for (const Eigen::AlignedBox3d& b : scene.pillars) {  // entry into a pillar (slab method)
    double t0 = 0.0, t1 = best;
    bool hit = true;
    for (int a = 0; a < 3 && hit; ++a) {
      if (std::abs(d[a]) < 1e-12) {
        hit = o[a] >= b.min()[a] && o[a] <= b.max()[a];
        continue;
      }
      double s0 = (b.min()[a] - o[a]) / d[a], s1 = (b.max()[a] - o[a]) / d[a];
      if (s0 > s1) std::swap(s0, s1);
      t0 = std::max(t0, s0);
      t1 = std::min(t1, s1);
      hit = t0 <= t1;
    }
    if (hit && t0 > 0) best = std::min(best, t0);
  }
  return best;
}

struct SweepConfig {
  int beams = 16;
  double elevation_min = -15.0 * M_PI / 180, elevation_max = 15.0 * M_PI / 180;
  int columns = 900;    // 0.4° azimuth steps
  double period = 0.1;  // s per sweep
  double noise = 0.0;   // range noise σ (m)
  double max_range = 60.0;
};

// One sweep starting at t0; T_world_lidar(t) gives the LiDAR's pose during it.
inline LidarScan sweep(const Scene& scene, double t0, const std::function<SE3(double)>& T_world_lidar,
                       const SweepConfig& c = {}, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  LidarScan scan;
  scan.time = t0;
  for (int k = 0; k < c.columns; ++k) {
    const double tau = c.period * k / c.columns;
    const SE3 T = T_world_lidar(t0 + tau);
    const double az = 2 * M_PI * k / c.columns;
    for (int b = 0; b < c.beams; ++b) {
      const double el = c.elevation_min + (c.elevation_max - c.elevation_min) * b / (c.beams - 1);
      const Eigen::Vector3d dir(std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), std::sin(el));
      const double r = cast(scene, T.translation(), T.rotation() * dir);
      if (!(r < c.max_range)) continue;
      const Eigen::Vector3d p = (r + c.noise * noise(rng)) * dir;
      scan.points.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), 1.0f,
                             static_cast<std::uint16_t>(b), static_cast<float>(tau)});
    }
  }
  return scan;
}

// An office-like room, 20 m x 12 m x 3 m, with pillars and furniture-sized boxes.
inline Scene office_room() {
  Scene s;
  s.room = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 12, 3));
  s.pillars = {Eigen::AlignedBox3d(Eigen::Vector3d(5, 3, 0), Eigen::Vector3d(5.5, 3.5, 3)),
               Eigen::AlignedBox3d(Eigen::Vector3d(12, 8, 0), Eigen::Vector3d(12.6, 8.4, 3)),
               Eigen::AlignedBox3d(Eigen::Vector3d(15, 2, 0), Eigen::Vector3d(17, 3, 0.8)),
               Eigen::AlignedBox3d(Eigen::Vector3d(3, 9, 0), Eigen::Vector3d(4.2, 11, 1.1)),
               Eigen::AlignedBox3d(Eigen::Vector3d(9, 1, 0), Eigen::Vector3d(9.3, 1.3, 2.0))};
  return s;
}

// A featureless corridor, 200 m x 2.4 m x 3 m.
inline Scene corridor() {
  Scene s;
  s.room = Eigen::AlignedBox3d(Eigen::Vector3d(-100, -1.2, 0), Eigen::Vector3d(100, 1.2, 3));
  return s;
}

}  // namespace fednav::test
