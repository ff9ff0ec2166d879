#pragma once
/// @file
/// Deterministic random numbers for the simulator: one independent stream per (seed, purpose),
/// the same bytes on every run and platform with the same standard library (mt19937_64 is fully
/// specified; the normal deviates use our own Box–Muller, not std::normal_distribution).

#include <Eigen/Core>

#include <cstdint>
#include <random>

namespace fednav::sim {

/// SplitMix64: a good 64-bit mixing function (seeds, hashes of lattice points).
[[nodiscard]] std::uint64_t mix64(std::uint64_t x);

/// A random stream.
class Rng {
 public:
  /// Stream `stream` of seed `seed`: different streams are independent.
  Rng(std::uint64_t seed, std::uint64_t stream) : engine_(mix64(seed ^ mix64(stream + 0x9E3779B97F4A7C15ULL))) {}
  /// Uniform in [0, 1).
  [[nodiscard]] double uniform();
  /// Standard normal.
  [[nodiscard]] double normal();
  /// Three independent standard normals.
  [[nodiscard]] Eigen::Vector3d normal3() { return {normal(), normal(), normal()}; }
  /// Raw 64 random bits.
  [[nodiscard]] std::uint64_t bits() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace fednav::sim
