#pragma once
/// @file
/// Point cloud files: PCD (ASCII, binary, binary_compressed; read by our own code, written through
/// PCL's io inside one .cpp), PLY (ASCII and binary), KITTI Velodyne `.bin` (float32 x y z reflectance) and
/// the fednav `.bin` of docs/design.md (float32 x y z intensity ring t per point, little-endian).
///
/// Fields mapped: x y z, intensity (PLY also `scalar_intensity`), ring (any integer or integral
/// float type), t / time (seconds after the sweep's start). Others are ignored.

#include <fednav/cloud/point_cloud.hpp>

#include <cstddef>
#include <string>

namespace fednav::io {

/// A cloud file format. `automatic` chooses by extension: .pcd, .ply, .bin (fednav or KITTI: a file
/// under a `velodyne/` folder, or whose size is a multiple of 16 bytes but not of 24, is KITTI;
/// otherwise fednav, unless its ring or time column is implausible, then KITTI).
enum class CloudFormat { automatic, pcd, ply, kitti_bin, fednav_bin };

/// Name of a format ("pcd", "ply", "kitti-bin", "fednav-bin", "automatic").
[[nodiscard]] const char* to_string(CloudFormat format);

/// What read_cloud_file found.
struct CloudReadResult {
  cloud::PointCloud cloud;                      ///< finite points only, with their attributes
  std::size_t dropped_non_finite = 0;           ///< points dropped because a coordinate was NaN or inf
  CloudFormat format = CloudFormat::automatic;  ///< the format actually read
};

/// Reads a cloud. Non-finite points are dropped and counted. Throws FileError naming the file when
/// it cannot be opened, is empty, truncated or malformed, has no points, or only non-finite points.
[[nodiscard]] CloudReadResult read_cloud_file(const std::string& path, CloudFormat format = CloudFormat::automatic);

/// read_cloud_file(path, format).cloud.
[[nodiscard]] cloud::PointCloud read_cloud(const std::string& path, CloudFormat format = CloudFormat::automatic);

/// Writes a cloud: .pcd as `DATA binary` (x y z F4, intensity F4, ring U2, t F4 when present),
/// .ply as binary_little_endian (same properties), .bin as fednav `.bin` (absent attributes as 0).
/// Throws FileError when the file cannot be written or the extension is unknown.
void write_cloud(const std::string& path, const cloud::PointCloud& cloud, CloudFormat format = CloudFormat::automatic);

// Per-format parsers of a file's bytes (`source` names it in errors). They keep non-finite points.

/// PCD (ascii, binary, binary_compressed), read by our own code, which checks the header and data
/// so that truncated or inconsistent files are refused with a clear message naming the file (and
/// the line, for header lines and ASCII records). PCL's reader is not used: it crashes on malformed
/// files (found by fuzz_pcd).
[[nodiscard]] cloud::PointCloud read_pcd(const std::string& path);
/// Writes PCD `DATA binary` through PCL.
void write_pcd(const std::string& path, const cloud::PointCloud& cloud);

/// PLY, ASCII or binary (either endianness); the `vertex` element is read, other elements skipped.
[[nodiscard]] cloud::PointCloud parse_ply(const std::string& bytes, const std::string& source);
/// Binary little-endian PLY bytes of a cloud.
[[nodiscard]] std::string format_ply(const cloud::PointCloud& cloud);

/// KITTI Velodyne `.bin`: float32 x y z reflectance per point (reflectance → intensity).
[[nodiscard]] cloud::PointCloud parse_kitti_bin(const std::string& bytes, const std::string& source);
/// fednav `.bin`: float32 x y z intensity ring t per point.
[[nodiscard]] cloud::PointCloud parse_fednav_bin(const std::string& bytes, const std::string& source);
/// fednav `.bin` bytes of a cloud (absent attributes written as 0).
[[nodiscard]] std::string format_fednav_bin(const cloud::PointCloud& cloud);

}  // namespace fednav::io
