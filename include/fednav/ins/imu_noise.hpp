#pragma once
/// @file
/// Noise figures of an IMU, in the units of EuRoC's sensor.yaml and of Allan-variance tools
/// (continuous-time spectral densities). Defaults: an MPU-9250-class MEMS IMU (InvenSense data sheet:
/// gyro rate noise 0.01 °/s/√Hz, accelerometer 300 µg/√Hz; bias instabilities from published Allan
/// analyses of that part), the 9-DoF class the paper's robot carries.

namespace fednav::ins {

/// Continuous-time IMU noise model: white noise on the rates plus a bias per axis that is a random
/// walk (correlation time 0) or a first-order Gauss–Markov process (correlation time τ > 0; then
/// the random-walk figure is the driving noise density of  ḃ = −b/τ + w).
struct ImuNoise {
  double gyro_noise_density = 1.75e-4;       ///< rad/s/√Hz (angle random walk); 0.01 °/s/√Hz
  double accel_noise_density = 2.94e-3;      ///< m/s²/√Hz (velocity random walk); 300 µg/√Hz
  double gyro_bias_random_walk = 2.0e-5;     ///< rad/s²/√Hz, drives the gyro bias
  double accel_bias_random_walk = 4.0e-4;    ///< m/s³/√Hz, drives the accelerometer bias
  double gyro_bias_correlation_time = 0.0;   ///< s; 0 = random walk, > 0 = Gauss–Markov
  double accel_bias_correlation_time = 0.0;  ///< s; 0 = random walk, > 0 = Gauss–Markov
};

/// The EuRoC VI-sensor's ADIS16448 figures from its sensor.yaml (the standard EuRoC values).
[[nodiscard]] ImuNoise euroc_adis16448_noise();

}  // namespace fednav::ins
