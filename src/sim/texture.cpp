#include <fednav/sim/random.hpp>
#include <fednav/sim/texture.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fednav::sim {
namespace {

// Value noise on a periodic lattice of `cells` cells per side, smooth (quintic fade) in [0, 1].
float value_noise(double x, double y, int cells, std::uint64_t seed) {
  const auto lattice = [&](int i, int j) {
    i = ((i % cells) + cells) % cells;
    j = ((j % cells) + cells) % cells;
    return static_cast<float>(mix64(seed ^ mix64(static_cast<std::uint64_t>(i) * 73856093ULL + j)) >> 40) / 16777216.0F;
  };
  const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
  const double fx = x - i, fy = y - j;
  const auto fade = [](double t) { return static_cast<float>(t * t * t * (t * (t * 6 - 15) + 10)); };
  const float u = fade(fx), v = fade(fy);
  const float a = lattice(i, j) + u * (lattice(i + 1, j) - lattice(i, j));
  const float b = lattice(i, j + 1) + u * (lattice(i + 1, j + 1) - lattice(i, j + 1));
  return a + v * (b - a);
}

// Fractal noise: octaves of value noise over a tile of n texels, base period n / cells.
float fbm(int x, int y, int n, int cells, int octaves, std::uint64_t seed) {
  float sum = 0, weight = 0, amplitude = 1;
  for (int o = 0; o < octaves; ++o) {
    const int c = cells << o;
    sum += amplitude * value_noise(static_cast<double>(x) * c / n, static_cast<double>(y) * c / n, c, seed + o);
    weight += amplitude;
    amplitude *= 0.5F;
  }
  return sum / weight;
}

std::vector<float> make_pattern(TextureKind kind, int n, std::uint64_t seed) {
  std::vector<float> t(static_cast<std::size_t>(n) * n, 1.0F);
  auto at = [&](int x, int y) -> float& { return t[static_cast<std::size_t>(y) * n + x]; };
  Rng rng(seed, 7);
  switch (kind) {
    case TextureKind::plain:
      break;
    case TextureKind::carpet:  // fine grain with mottling
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          at(x, y) = 0.55F + 0.5F * fbm(x, y, n, 64, 2, seed) + 0.4F * fbm(x, y, n, 8, 2, seed + 9) - 0.2F;
      break;
    case TextureKind::concrete:
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) at(x, y) = 0.7F + 0.6F * fbm(x, y, n, 16, 4, seed);
      break;
    case TextureKind::wood:  // grain along u, rings perturbed by noise
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const float w = 0.5F + 0.5F * std::sin(static_cast<float>(y) * 0.35F + 9.0F * fbm(x, y, n, 4, 3, seed));
          at(x, y) = 0.7F + 0.55F * w + 0.2F * fbm(x, y, n, 32, 2, seed + 3);
        }
      break;
    case TextureKind::brick: {  // 0.25 m x 0.08 m bricks (1 cm texels), 1 cm mortar, staggered rows
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const int row = y / 8, xs = x + (row % 2) * 12;
          const bool mortar = (y % 8 == 0) || (xs % 25 == 0);
          const float shade =
              0.75F + 0.5F * static_cast<float>(mix64(seed ^ mix64(row * 1000 + xs / 25)) >> 40) / 16777216.0F;
          at(x, y) = mortar ? 1.8F : shade * (0.85F + 0.3F * fbm(x, y, n, 32, 2, seed));
        }
      break;
    }
    case TextureKind::poster: {  // light paper with blocks, discs and rows of text-like bars
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) at(x, y) = 1.4F;
      for (int k = 0; k < 90; ++k) {
        const int cx = static_cast<int>(rng.uniform() * n), cy = static_cast<int>(rng.uniform() * n);
        const int w = 8 + static_cast<int>(rng.uniform() * n / 6), h = 8 + static_cast<int>(rng.uniform() * n / 6);
        const float g = 0.15F + 1.3F * static_cast<float>(rng.uniform());
        const int shape = static_cast<int>(rng.uniform() * 3);
        for (int y = -h; y <= h; ++y)
          for (int x = -w; x <= w; ++x) {
            const bool inside = shape == 0 ? true
                                : shape == 1
                                    ? (x * x) / double(w * w) + (y * y) / double(h * h) <= 1.0
                                    : (std::abs(y) < h / 2 && ((x + w) / 6) % 3 != 2 && ((y + h) / 4) % 2 == 0);
            if (inside) at(((cx + x) % n + n) % n, ((cy + y) % n + n) % n) = g;
          }
      }
      break;
    }
  }
  return t;
}

}  // namespace

TextureBank::TextureBank(const World& world, std::uint64_t seed) {
  // Tile size (texels) and texel size (m) per kind, in TextureKind order.
  const int sizes[] = {1, 512, 256, 256, 256, 256};
  const double texels[] = {1.0, 0.004, 0.008, 0.005, 0.01, 0.008};
  for (int k = 0; k < 6; ++k) {
    Tile tile;
    tile.texel = texels[k];
    tile.size.push_back(sizes[k]);
    tile.levels.push_back(make_pattern(static_cast<TextureKind>(k), sizes[k], mix64(seed * 31 + k)));
    while (tile.size.back() > 1) {  // mip chain: 2x2 box filter
      const int n = tile.size.back() / 2;
      const std::vector<float>& fine = tile.levels.back();
      std::vector<float> coarse(static_cast<std::size_t>(n) * n);
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const std::size_t i = static_cast<std::size_t>(2 * y) * (2 * n) + 2 * x;
          coarse[static_cast<std::size_t>(y) * n + x] =
              0.25F * (fine[i] + fine[i + 1] + fine[i + 2 * n] + fine[i + 2 * n + 1]);
        }
      tile.size.push_back(n);
      tile.levels.push_back(std::move(coarse));
    }
    tiles_.push_back(std::move(tile));
  }
  Rng rng(seed, 11);
  for (const Face& f : world.faces) {
    const Material& m = world.materials[static_cast<std::size_t>(f.material)];
    face_kind_.push_back(static_cast<int>(m.texture));
    face_albedo_.push_back(static_cast<float>(m.albedo));
    // Two statements: the order of the draws must not be left to the compiler (a seed gives the
    // same images with any compiler).
    const auto v = static_cast<float>(rng.uniform() * 10.0);
    const auto u = static_cast<float>(rng.uniform() * 10.0);
    face_offset_.emplace_back(u, v);
  }
}

float TextureBank::reflectance(int face, const Eigen::Vector2d& uv, double footprint) const {
  const auto f = static_cast<std::size_t>(face);
  const float albedo = face_albedo_[f];
  const Tile& tile = tiles_[static_cast<std::size_t>(face_kind_[f])];
  if (tile.size.front() == 1) return albedo;
  const double ratio = footprint / tile.texel;
  const auto level = ratio <= 1.0
                         ? std::size_t{0}
                         : std::min<std::size_t>(static_cast<std::size_t>(std::ilogb(ratio)), tile.levels.size() - 1);
  const auto mask = static_cast<long>(tile.size[level] - 1);  // sizes are powers of two
  const double scale = 1.0 / (tile.texel * static_cast<double>(1 << level));
  const auto x = static_cast<long>(std::floor((uv.x() + face_offset_[f].x()) * scale)) & mask;
  const auto y = static_cast<long>(std::floor((uv.y() + face_offset_[f].y()) * scale)) & mask;
  return std::min(1.0F, albedo * tile.levels[level][static_cast<std::size_t>((y * (mask + 1)) + x)]);
}

}  // namespace fednav::sim
