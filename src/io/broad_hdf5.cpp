#include <fednav/core/error.hpp>
#include <fednav/io/broad_hdf5.hpp>

#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace fednav::io {
namespace {

// Closes an HDF5 handle on scope exit.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  [[nodiscard]] hid_t get() const { return id_; }
  [[nodiscard]] bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// Silences HDF5's own error printing while a reader runs (errors become FileError instead).
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// Reads a 2D dataset of `cols` columns (stored N × cols, or cols × N) as row-major doubles.
std::vector<double> read_matrix(hid_t file, const std::string& path, const char* name, int cols, std::size_t& rows) {
  Handle set(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
  if (!set.valid()) throw FileError(path, std::string("dataset '") + name + "' is missing");
  Handle space(H5Dget_space(set.get()), H5Sclose);
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank != 2 || H5Sget_simple_extent_dims(space.get(), dims, nullptr) != 2) {
    throw FileError(path, std::string("dataset '") + name + "' is not two-dimensional");
  }
  const bool transposed = dims[1] != static_cast<hsize_t>(cols);
  if (transposed && dims[0] != static_cast<hsize_t>(cols)) {
    throw FileError(path, std::string("dataset '") + name + "' does not have " + std::to_string(cols) + " columns");
  }
  const std::size_t n = transposed ? dims[1] : dims[0];
  std::vector<double> raw(n * static_cast<std::size_t>(cols));
  if (H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) < 0) {
    throw FileError(path, std::string("cannot read dataset '") + name + "' as numbers");
  }
  rows = n;
  if (!transposed) return raw;
  std::vector<double> out(raw.size());
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t c = 0; c < static_cast<std::size_t>(cols); ++c) out[r * cols + c] = raw[c * n + r];
  }
  return out;
}

// Reads the one-byte boolean (h5py enum or uint8) dataset `movement`.
std::vector<bool> read_flags(hid_t file, const std::string& path, const char* name) {
  Handle set(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
  if (!set.valid()) throw FileError(path, std::string("dataset '") + name + "' is missing");
  Handle space(H5Dget_space(set.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  Handle type(H5Dget_type(set.get()), H5Tclose);
  Handle native(H5Tget_native_type(type.get(), H5T_DIR_ASCEND), H5Tclose);
  if (n < 0 || H5Tget_size(native.get()) != 1) {
    throw FileError(path, std::string("dataset '") + name + "' is not a one-byte boolean");
  }
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(n));
  if (H5Dread(set.get(), native.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) < 0) {
    throw FileError(path, std::string("cannot read dataset '") + name + "'");
  }
  std::vector<bool> out(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) out[i] = raw[i] != 0;
  return out;
}

double read_rate(hid_t file, const std::string& path) {
  if (H5Aexists(file, "sampling_rate") <= 0) throw FileError(path, "attribute 'sampling_rate' is missing");
  Handle attr(H5Aopen(file, "sampling_rate", H5P_DEFAULT), H5Aclose);
  double rate = 0.0;
  if (!attr.valid() || H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &rate) < 0) {
    throw FileError(path, "cannot read attribute 'sampling_rate'");
  }
  if (!(rate > 0.0) || !std::isfinite(rate)) {
    throw FileError(path, "sampling_rate must be positive, got " + std::to_string(rate));
  }
  return rate;
}

}  // namespace

BroadTrial read_broad_hdf5(const std::string& path) {
  const QuietErrors quiet;
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) throw FileError(path, "cannot open as an HDF5 file");
  BroadTrial trial;
  trial.sampling_rate = read_rate(file.get(), path);
  std::size_t n_gyr = 0, n_acc = 0, n_mag = 0, n_quat = 0, n_pos = 0;
  const auto gyr = read_matrix(file.get(), path, "imu_gyr", 3, n_gyr);
  const auto acc = read_matrix(file.get(), path, "imu_acc", 3, n_acc);
  const auto mag = read_matrix(file.get(), path, "imu_mag", 3, n_mag);
  const auto quat = read_matrix(file.get(), path, "opt_quat", 4, n_quat);
  const auto pos = read_matrix(file.get(), path, "opt_pos", 3, n_pos);
  trial.movement = read_flags(file.get(), path, "movement");
  if (n_acc != n_gyr || n_mag != n_gyr || n_quat != n_gyr || n_pos != n_gyr || trial.movement.size() != n_gyr) {
    throw FileError(path, "datasets have different lengths");
  }
  trial.imu.resize(n_gyr);
  trial.mag.resize(n_gyr);
  trial.opt_quat.resize(n_gyr);
  trial.opt_pos.resize(n_gyr);
  for (std::size_t k = 0; k < n_gyr; ++k) {
    const double t = static_cast<double>(k) / trial.sampling_rate;
    trial.imu[k].time = t;
    trial.imu[k].angular_velocity = Eigen::Vector3d(gyr[3 * k], gyr[3 * k + 1], gyr[3 * k + 2]);
    trial.imu[k].specific_force = Eigen::Vector3d(acc[3 * k], acc[3 * k + 1], acc[3 * k + 2]);
    trial.mag[k].time = t;
    trial.mag[k].field = Eigen::Vector3d(mag[3 * k], mag[3 * k + 1], mag[3 * k + 2]);
    trial.opt_quat[k] = Eigen::Quaterniond(quat[4 * k], quat[4 * k + 1], quat[4 * k + 2], quat[4 * k + 3]);
    trial.opt_pos[k] = Eigen::Vector3d(pos[3 * k], pos[3 * k + 1], pos[3 * k + 2]);
  }
  return trial;
}

}  // namespace fednav::io
