#pragma once
/// @file
/// Pictures a person wants to look at after a simulation: a top-down map of the world with the
/// path, and a LiDAR sweep in bird's-eye view (RGB images, written by the simulator as PNG).

#include <fednav/core/sensor_data.hpp>
#include <fednav/io/image_png.hpp>
#include <fednav/sim/world.hpp>

#include <Eigen/Core>

#include <vector>

namespace fednav::sim {

/// Top-down map: walls black, furniture grey by height, floor light; the path in red with its
/// start (green disc) and end (blue square); a 1 m grid, bolder every 5 m.
[[nodiscard]] io::Image8 render_map(const World& world, const std::vector<Eigen::Vector2d>& path,
                                    double metres_per_pixel = 0.04);

/// Bird's-eye view of a sweep in the sensor frame (forward +x up, +y left), coloured by ring, with
/// range circles every 5 m, out to `half_extent` metres.
[[nodiscard]] io::Image8 render_scan_bev(const LidarScan& scan, double half_extent = 20.0, int size = 800);

}  // namespace fednav::sim
