#pragma once
/// @file
/// Procedural surface textures, deterministic per seed: posters (blocks, discs, text-like bars),
/// wood grain, carpet, brick with mortar, concrete; `plain` is untextured on purpose (white walls).
/// Each pattern is precomputed once as a periodic tile with a mip chain (box-filtered levels), so
/// that a lookup costs a few nanoseconds and distant surfaces do not alias. Every face gets its own
/// offset into the tile, so two posters differ.

#include <fednav/sim/world.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace fednav::sim {

/// The reflectance of every face of a world at any texture coordinate.
class TextureBank {
 public:
  TextureBank(const World& world, std::uint64_t seed);

  /// Grey reflectance in [0, 1] of `face` at `uv` (m); `footprint` is the size (m) one pixel
  /// covers on the surface, which picks the mip level.
  [[nodiscard]] float reflectance(int face, const Eigen::Vector2d& uv, double footprint) const;

 private:
  struct Tile {
    double texel = 0.01;                     // m per texel at level 0
    std::vector<int> size;                   // texels per side, per level (square, power of two)
    std::vector<std::vector<float>> levels;  // multiplier of the material albedo (mean ≈ 1)
  };
  std::vector<Tile> tiles_;                   // one per TextureKind
  std::vector<Eigen::Vector2f> face_offset_;  // m
  std::vector<float> face_albedo_;
  std::vector<int> face_kind_;
};

}  // namespace fednav::sim
