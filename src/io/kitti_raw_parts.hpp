#pragma once
// Pieces of a KITTI raw drive (devkit_raw_data readme): the date-time stamp files and the OXTS
// GPS/IMU records. Errors name the file and line.

#include <fednav/core/nav_state.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/io/dataset.hpp>

#include "io/kitti_calib.hpp"

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fednav::io::detail {

/// Parses `YYYY-MM-DD HH:MM:SS.fffffffff` (the stamps of timestamps.txt) as seconds since
/// 1970-01-01 00:00 of the same clock (the files carry no zone; only differences matter). Throws
/// ParseError naming `source` and `line`.
Time parse_kitti_timestamp(std::string_view text, const std::string& source, std::size_t line);

/// Reads a timestamps file: one stamp per line, strictly increasing; blank lines are errors
/// (line i is frame i). Throws FileError / ParseError.
std::vector<Time> read_kitti_timestamps(const std::string& path);

/// One OXTS record: the 30 values of an `oxts/data/NNNNNNNNNN.txt` file, in the devkit's order
/// (lat lon alt roll pitch yaw vn ve vf vl vu ax ay az af al au wx wy wz wf wl wu pos_accuracy
/// vel_accuracy navstat numsats posmode velmode orimode).
using OxtsRecord = std::array<double, 30>;

/// Reads one OXTS file (one line of 30 numbers). Throws FileError / ParseError.
OxtsRecord read_oxts_file(const std::string& path);

/// The IMU sample of a record: body-axis rates wx wy wz and accelerations ax ay az (x forward,
/// y left, z up; gravity included).
ImuSample oxts_imu_sample(const OxtsRecord& r, Time time);

/// The poses of the records (the devkit's convertOxtsToPose): Mercator x/y with the first record's
/// latitude as scale, altitude as z, R = Rz(yaw) Ry(pitch) Rx(roll); the world frame is
/// x east, y north, z up with its origin at the first record. Velocity from ve, vn, vu.
std::vector<NavState> oxts_states(const std::vector<OxtsRecord>& records, const std::vector<Time>& times);

/// The numbered files of `dir/data` paired with the stamps of `dir/<stamps>` (a stamp without a
/// file is skipped with a note; a file without a stamp is an error).
std::vector<FileEntry> kitti_raw_index(const std::filesystem::path& dir, const char* extension, const char* stamps,
                                       DatasetContents& c);
/// A calibration file of the drive: in the drive folder or in its parent (the day's folder).
std::optional<KittiCalib> kitti_raw_calib(const std::filesystem::path& root, const char* name);
/// The calibration, or a FileError naming the file expected and why it is needed.
const KittiCalib& kitti_raw_require(const std::optional<KittiCalib>& calib, const std::filesystem::path& root,
                                    const char* name, const char* why);
/// Adds camera 00 (kitti_raw_camera.cpp); T_body_velo relates the body to the velodyne.
void add_kitti_raw_camera(const std::filesystem::path& root, bool body_is_camera, const SE3& T_body_velo,
                          DatasetContents& c);

}  // namespace fednav::io::detail
