#include <fednav/sim/imu_model.hpp>

#include <cmath>
#include <numbers>

namespace fednav::sim {
namespace {

constexpr double kEarthRate = 7.2921150e-5;  // rad/s (WGS-84)

Eigen::Vector3d quantise(const Eigen::Vector3d& v, double q) {
  if (q <= 0.0) return v;
  return (v / q).array().round().matrix() * q;
}

}  // namespace

ImuSample ideal_imu(const NavState& truth, double gravity) {
  const Eigen::Matrix3d R_world_body = truth.T_world_body.rotation().matrix();
  ImuSample s;
  s.time = truth.time;
  s.angular_velocity = truth.angular_velocity_body;
  s.specific_force = R_world_body.transpose() * (truth.acceleration_world - Eigen::Vector3d(0, 0, -gravity));
  return s;
}

double WarmUp::above_ambient(double t) const {
  return enabled ? rise * (1.0 - std::exp(-(t + on_before) / time_constant)) : 0.0;
}

ImuSimulator::ImuSimulator(const ImuModelConfig& config, std::uint64_t seed) : config_(config), rng_(seed, 101) {
  for (auto [triad, e] : {std::pair{&gyro_, &config_.gyro}, std::pair{&accel_, &config_.accel}}) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        triad->M(r, c) = (r == c ? 1.0 + e->scale_factor * rng_.normal() : e->misalignment * rng_.normal());
    triad->turn_on = e->turn_on_bias * rng_.normal3();
    triad->markov = e->bias_instability * rng_.normal3();
  }
  // Drawn after the other errors so that switching the warm-up off leaves them as they were.
  gyro_.temperature_coefficient = config_.gyro.temperature_coefficient * rng_.normal3();
  accel_.temperature_coefficient = config_.accel.temperature_coefficient * rng_.normal3();
}

Eigen::Vector3d ImuSimulator::corrupt(const Eigen::Vector3d& x, const TriadErrors& e, double warming, Triad& s) {
  const double dt = 1.0 / config_.rate_hz;
  s.walk += e.random_walk * std::sqrt(dt) * rng_.normal3();
  const double phi = std::exp(-dt / e.correlation_time);
  s.markov = phi * s.markov + e.bias_instability * std::sqrt(1.0 - phi * phi) * rng_.normal3();
  const Eigen::Vector3d white = e.noise_density * std::sqrt(config_.rate_hz) * rng_.normal3();
  const Eigen::Vector3d thermal = warming * s.temperature_coefficient;
  return quantise(s.M * x + s.turn_on + s.walk + s.markov + thermal + white, e.quantum);
}

ImuSample ImuSimulator::measure(const NavState& truth) {
  ImuSample s = ideal_imu(truth, config_.gravity);
  if (config_.earth_rate) {
    const double lat = config_.latitude_deg * std::numbers::pi / 180.0;
    const Eigen::Vector3d w_ie(0.0, kEarthRate * std::cos(lat), kEarthRate * std::sin(lat));  // ENU
    s.angular_velocity += truth.T_world_body.rotation().inverse() * w_ie;
  }
  if (!config_.errors) return s;
  const double warming = config_.warm_up.above_ambient(truth.time) - config_.warm_up.above_ambient(0.0);
  s.angular_velocity = corrupt(s.angular_velocity, config_.gyro, warming, gyro_);
  s.specific_force = corrupt(s.specific_force, config_.accel, warming, accel_);
  return s;
}

MagSimulator::MagSimulator(const MagModelConfig& config, std::uint64_t seed) : config_(config), rng_(seed, 202) {
  hard_iron_ = config_.hard_iron_sigma * rng_.normal3();
}

MagnetometerSample MagSimulator::measure(const NavState& truth) {
  MagnetometerSample m;
  m.time = truth.time;
  m.field = truth.T_world_body.rotation().inverse() * config_.field_world;
  if (config_.errors) m.field = quantise(m.field + hard_iron_ + config_.noise_sigma * rng_.normal3(), config_.quantum);
  return m;
}

}  // namespace fednav::sim
