#include <fednav/core/error.hpp>
#include <fednav/io/text_table.hpp>

#include "io/kitti_calib.hpp"

#include <Eigen/Core>

#include <charconv>
#include <cmath>
#include <sstream>

namespace fednav::io::detail {

KittiCalib KittiCalib::read(const std::string& path) {
  KittiCalib calib;
  calib.path_ = path;
  std::istringstream text(read_text_file(path));
  std::string line;
  std::size_t number = 0;
  while (std::getline(text, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto colon = line.find(':');
    const auto start = line.find_first_not_of(" \t");
    if (colon == std::string::npos || colon == start) throw ParseError(path, number, "expected 'KEY: values'");
    const std::string key = line.substr(start, colon - start);
    if (calib.entries_.count(key) != 0) throw ParseError(path, number, "key " + key + " repeats");
    calib.entries_[key] = Entry{number, line.substr(colon + 1)};
  }
  if (calib.entries_.empty()) throw FileError(path, "no calibration keys (empty file)");
  return calib;
}

std::vector<double> KittiCalib::numbers(const std::string& key, std::size_t count) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) throw FileError(path_, "no key " + key);
  std::istringstream fields(it->second.text);
  std::vector<double> values;
  std::string field;
  while (fields >> field) {
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (ec != std::errc() || ptr != field.data() + field.size() || !std::isfinite(value)) {
      throw ParseError(path_, it->second.line, key + ": '" + field + "' is not a finite number");
    }
    values.push_back(value);
  }
  if (values.size() != count) {
    throw ParseError(path_, it->second.line,
                     key + ": expected " + std::to_string(count) + " numbers, got " + std::to_string(values.size()));
  }
  return values;
}

SE3 KittiCalib::rigid(const std::vector<double>& r, const double* t, const std::string& key) const {
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R(i, j) = r[static_cast<std::size_t>(3 * i + j)];
  }
  const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orthogonality < 1e-3) || !(R.determinant() > 0.0)) {
    throw ParseError(path_, entries_.at(key).line,
                     key + ": not a rotation (|R^T R - I| = " + std::to_string(orthogonality) + ")");
  }
  return SE3(SO3(R), Eigen::Vector3d(t[0], t[1], t[2]));
}

SE3 KittiCalib::transform_3x4(const std::string& key) const {
  const std::vector<double> v = numbers(key, 12);
  const std::vector<double> r{v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10]};
  const double t[3] = {v[3], v[7], v[11]};
  return rigid(r, t, key);
}

SE3 KittiCalib::rotation_3x3(const std::string& key) const {
  const double t[3] = {0.0, 0.0, 0.0};
  return rigid(numbers(key, 9), t, key);
}

SE3 KittiCalib::transform_r_t(const std::string& r_key, const std::string& t_key) const {
  const std::vector<double> r = numbers(r_key, 9);
  const std::vector<double> t = numbers(t_key, 3);
  return rigid(r, t.data(), r_key);
}

}  // namespace fednav::io::detail
