#pragma once
/// @file
/// The IMU and magnetometer models. Conventions: navigation frame ENU (x east, y north, z up),
/// gravity g_w = (0, 0, −g); the accelerometer measures the specific force
/// f_b = R_world_body^T (a_w − g_w) (so a still, level IMU reads (0, 0, +g)), the gyroscope the
/// body rate ω_b (plus, optionally, the Earth rate). The IMU frame is the body frame.
///
/// Error model per axis (sensor s = gyro or accel):
///     y = M x + b_turn_on + b_rw(t) + b_gm(t) + k (T(t) − T(0)) + n,
/// then quantised; M = I + scale-factor diagonal + misalignment off-diagonals (fixed per seed),
/// b_rw a random walk (random_walk density), b_gm a first-order Gauss–Markov process (bias
/// instability σ, correlation time τ), k a bias-temperature coefficient per axis (drawn per seed)
/// times the die's warm-up since the first sample, n white noise (noise density · √rate).
///
/// Defaults: InvenSense MPU-9250 product specification PS-MPU-9250A-01 rev 1.1 — gyro rate noise
/// 0.01 °/s/√Hz, accel noise 300 µg/√Hz, ±250 °/s and ±2 g ranges with 16-bit output (LSB
/// 1/131 °/s and 1/16384 g), AK8963 magnetometer 0.15 µT/LSB. The datasheet does not give bias
/// stability or random walk; those defaults are typical Allan-variance figures of MPU-9250-class
/// parts. Scale factor (datasheet ±3 %) and cross-axis (±2 %) errors and the zero-rate offsets
/// (±5 °/s, ±60 mg) are modelled as the residuals after a standard bench calibration (0.3 %,
/// 0.1°, 0.05 °/s, 5 mg), which is how such a part is used on a robot. Temperature: the datasheet
/// bounds the zero-rate output change over −40…+85 °C at ±30 °/s (±0.24 °/s/K) and the zero-g
/// change at ±1.5 mg/K; a bench calibration at room temperature does not remove them, so the
/// coefficients are drawn with σ = a third of those bounds (0.08 °/s/K, 0.5 mg/K).

#include <fednav/core/nav_state.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/sim/random.hpp>

#include <Eigen/Core>

namespace fednav::sim {

/// Errors of one triad (gyroscope or accelerometer).
struct TriadErrors {
  double noise_density = 0.0;            ///< unit/√Hz (white noise)
  double random_walk = 0.0;              ///< unit/s/√Hz (bias diffusion)
  double bias_instability = 0.0;         ///< unit, σ of the Gauss–Markov bias
  double correlation_time = 100.0;       ///< s, of the Gauss–Markov bias
  double turn_on_bias = 0.0;             ///< unit, σ of the constant bias drawn per seed
  double scale_factor = 0.0;             ///< σ of the relative scale error per axis
  double misalignment = 0.0;             ///< rad, σ of each cross-axis coupling term
  double quantum = 0.0;                  ///< unit per LSB (0 = no quantisation)
  double temperature_coefficient = 0.0;  ///< unit/K, σ of the bias-temperature coefficient per axis
};

/// The die temperature after power-on, T(t) = T_ambient + rise·(1 − exp(−(t + on_before)/τ)):
/// the part and the board around it warm up with a time constant of minutes.
struct WarmUp {
  bool enabled = true;           ///< false: constant temperature (no temperature drift)
  double rise = 6.0;             ///< K, die temperature above ambient once warm
  double time_constant = 300.0;  ///< s
  double on_before = 30.0;       ///< s the IMU has been powered before the first sample (t = 0)
  /// Temperature above ambient at time t (s since the first sample).
  [[nodiscard]] double above_ambient(double t) const;
};

/// IMU model configuration (defaults: MPU-9250, see the file comment).
struct ImuModelConfig {
  double rate_hz = 200.0;
  double gravity = 9.81;       ///< m/s²
  bool errors = true;          ///< false: ideal measurements
  bool earth_rate = false;     ///< add the Earth rate to the gyroscope
  double latitude_deg = 39.9;  ///< for the Earth rate
  TriadErrors gyro{1.745e-4, 2.0e-5, 4.8e-5, 100.0, 8.7e-4, 0.003, 1.7e-3, 1.332e-4, 1.396e-3};  ///< rad/s
  TriadErrors accel{2.943e-3, 4.0e-4, 3.9e-4, 100.0, 0.049, 0.003, 1.7e-3, 5.985e-4, 4.9e-3};    ///< m/s²
  WarmUp warm_up;
};

/// Magnetometer model configuration (AK8963 inside the MPU-9250).
struct MagModelConfig {
  double rate_hz = 100.0;
  bool errors = true;
  /// Earth field in ENU, µT (IGRF near Beijing: 28 µT horizontal north, 47 µT down; declination ignored).
  Eigen::Vector3d field_world{0.0, 28.0, -47.0};
  double noise_sigma = 0.6;      ///< µT per sample
  double hard_iron_sigma = 1.0;  ///< µT, σ of the constant offset drawn per seed
  double quantum = 0.15;         ///< µT per LSB
};

/// The ideal IMU reading of a ground-truth state (specific force and body rate, no Earth rate).
[[nodiscard]] ImuSample ideal_imu(const NavState& truth, double gravity);

/// A stateful IMU: call `measure` at consecutive sample times.
class ImuSimulator {
 public:
  ImuSimulator(const ImuModelConfig& config, std::uint64_t seed);
  [[nodiscard]] ImuSample measure(const NavState& truth);

 private:
  struct Triad {
    Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
    Eigen::Vector3d turn_on = Eigen::Vector3d::Zero(), walk = Eigen::Vector3d::Zero(), markov = Eigen::Vector3d::Zero();
    Eigen::Vector3d temperature_coefficient = Eigen::Vector3d::Zero();
  };
  /// `warming`: K of die warm-up since the first sample.
  Eigen::Vector3d corrupt(const Eigen::Vector3d& x, const TriadErrors& e, double warming, Triad& s);
  ImuModelConfig config_;
  Rng rng_;
  Triad gyro_, accel_;
};

/// A stateful magnetometer.
class MagSimulator {
 public:
  MagSimulator(const MagModelConfig& config, std::uint64_t seed);
  [[nodiscard]] MagnetometerSample measure(const NavState& truth);

 private:
  MagModelConfig config_;
  Rng rng_;
  Eigen::Vector3d hard_iron_ = Eigen::Vector3d::Zero();
};

}  // namespace fednav::sim
