#pragma once
// KITTI calibration files: one `KEY: values` per line (calib.txt of the odometry benchmark;
// calib_cam_to_cam.txt, calib_velo_to_cam.txt, calib_imu_to_velo.txt of the raw data). Values are
// kept as text until a reader asks for a key as numbers; every error names the file and line.

#include <fednav/core/se3.hpp>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace fednav::io::detail {

/// The keys of one calibration file.
class KittiCalib {
 public:
  /// Reads `path`; throws FileError when it cannot be read, ParseError for a line without `KEY:`
  /// or a repeated key.
  static KittiCalib read(const std::string& path);

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] bool has(const std::string& key) const { return entries_.count(key) != 0; }
  /// The values of `key`, exactly `count` numbers; throws FileError (key absent) or ParseError.
  [[nodiscard]] std::vector<double> numbers(const std::string& key, std::size_t count) const;
  /// A 3x4 row-major [R | t] key (`Tr`, `P0`... as a transform), R checked to be a rotation.
  [[nodiscard]] SE3 transform_3x4(const std::string& key) const;
  /// A 3x3 row-major rotation key (`R_rect_00`) as a transform without translation.
  [[nodiscard]] SE3 rotation_3x3(const std::string& key) const;
  /// The transform of a raw-data file with separate `R` (9 numbers, row-major) and `T` (3) keys.
  [[nodiscard]] SE3 transform_r_t(const std::string& r_key, const std::string& t_key) const;

 private:
  struct Entry {
    std::size_t line = 0;
    std::string text;
  };
  [[nodiscard]] SE3 rigid(const std::vector<double>& r, const double* t, const std::string& key) const;
  std::string path_;
  std::map<std::string, Entry> entries_;
};

}  // namespace fednav::io::detail
