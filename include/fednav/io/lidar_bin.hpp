#pragma once
/// @file
/// The fednav LiDAR scan file (`lidar0/data/<ns>.bin`): little-endian float32 records
/// `x, y, z, intensity, ring, t` per point (24 bytes), x/y/z in metres in the sensor frame, ring the
/// beam index (0 = lowest) stored as a float, t the time after the scan start in seconds.
/// (KITTI's .bin has 4 floats per point; it is read by the cloud readers, not here.)

#include <fednav/core/sensor_data.hpp>

#include <string>
#include <vector>

namespace fednav::io {

/// Reads the points of one scan. Throws FileError when the file is missing, its size is not a
/// multiple of 24 bytes, or a value is not finite or a ring is not a small non-negative integer.
[[nodiscard]] std::vector<LidarPoint> read_lidar_bin(const std::string& path);

/// Writes the points of one scan. Throws FileError.
void write_lidar_bin(const std::string& path, const std::vector<LidarPoint>& points);

}  // namespace fednav::io
