#pragma once
/// @file
/// Trials of BROAD, the Berlin Robust Orientation Estimation Assessment Dataset (Laidig, Caruso,
/// Cereatti, Seel, Data 6(7), 2021; CC BY 4.0): a real 9-axis IMU with optical motion-capture
/// truth, one HDF5 file per trial (`data_hdf5/<trial>.hdf5`). Each file holds N samples of
/// `imu_gyr` (rad/s), `imu_acc` (m/s²), `imu_mag` (µT), `opt_quat` (w, x, y, z: the IMU's orientation
/// w.r.t. an ENU reference frame, NaN where the markers were lost), `opt_pos` (m), `movement`
/// (samples to score), and the attribute `sampling_rate` (Hz). HDF5 stays inside broad_hdf5.cpp.

#include <fednav/core/sensor_data.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace fednav::io {

/// One BROAD trial; every vector has one entry per sample, sample k at time k / sampling_rate.
struct BroadTrial {
  double sampling_rate = 0.0;                ///< Hz (285.714 for BROAD)
  std::vector<ImuSample> imu;                ///< gyroscope and accelerometer, IMU frame
  std::vector<MagnetometerSample> mag;       ///< magnetometer, IMU frame, µT
  std::vector<Eigen::Quaterniond> opt_quat;  ///< truth R_enu_imu (Hamilton); NaN where unknown
  std::vector<Eigen::Vector3d> opt_pos;      ///< truth position, m; NaN where unknown
  std::vector<bool> movement;                ///< true for the samples the benchmark scores
};

/// Reads a BROAD trial file. Throws FileError when the file cannot be opened, a dataset is missing
/// or has the wrong shape, the lengths differ, or the sampling rate is not positive.
[[nodiscard]] BroadTrial read_broad_hdf5(const std::string& path);

}  // namespace fednav::io
