#include <fednav/sim/realism.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fednav::sim {

std::vector<AllanPoint> allan_deviation(const std::vector<double>& x, double rate_hz, int per_decade) {
  const std::size_t n = x.size();
  std::vector<double> cumulative(n + 1, 0.0);  // running sum, so that each cluster mean is O(1)
  for (std::size_t i = 0; i < n; ++i) cumulative[i + 1] = cumulative[i] + x[i];
  std::vector<AllanPoint> curve;
  std::size_t last = 0;
  for (int k = 0;; ++k) {
    const auto m = static_cast<std::size_t>(std::round(std::pow(10.0, static_cast<double>(k) / per_decade)));
    if (m == last) continue;
    if (10 * m > n) break;
    last = m;
    // σ²(τ) = ½ ⟨(ȳ_{i+m} − ȳ_i)²⟩ over all overlapping pairs of clusters of m samples.
    double sum = 0.0;
    const std::size_t pairs = n - 2 * m + 1;
    for (std::size_t i = 0; i < pairs; ++i) {
      const double d = (cumulative[i + 2 * m] - 2.0 * cumulative[i + m] + cumulative[i]) / static_cast<double>(m);
      sum += d * d;
    }
    curve.push_back({static_cast<double>(m) / rate_hz, std::sqrt(0.5 * sum / static_cast<double>(pairs))});
  }
  return curve;
}

AllanFigures allan_figures(const std::vector<AllanPoint>& curve) {
  AllanFigures f;
  if (curve.empty()) return f;
  f.noise_density = curve.front().deviation * std::sqrt(curve.front().tau);
  double lowest = curve.front().deviation;
  for (const AllanPoint& p : curve) {
    lowest = std::min(lowest, p.deviation);
    if (p.tau >= 0.1 * curve.back().tau) f.random_walk = std::max(f.random_walk, p.deviation * std::sqrt(3.0 / p.tau));
  }
  f.bias_instability = lowest / 0.664;
  return f;
}

namespace {

int pixel(const io::Image8& image, int u, int v) { return image.pixels[static_cast<std::size_t>(v) * image.width + u]; }

}  // namespace

void NoiseMeter::add(const io::Image8& image) {
  constexpr int kBlock = 8;
  const double bin_width = 256.0 / static_cast<double>(blocks_.size());
  for (int v0 = 1; v0 + kBlock < image.height; v0 += kBlock)
    for (int u0 = 1; u0 + kBlock < image.width; u0 += kBlock) {
      double sum = 0.0, laplacian = 0.0, gradient = 0.0;
      bool clipped = false;  // a saturated or black pixel hides the noise
      for (int v = v0; v < v0 + kBlock; ++v)
        for (int u = u0; u < u0 + kBlock; ++u) {
          sum += pixel(image, u, v);
          clipped = clipped || pixel(image, u, v) == 0 || pixel(image, u, v) == 255;
          // Immerkær's mask [1 −2 1; −2 4 −2; 1 −2 1]: the difference of two Laplacians, blind to
          // a locally planar image, σ = √(π/2) · mean|I∗M| / 6 for white noise.
          int m = 4 * pixel(image, u, v);
          m -= 2 * (pixel(image, u - 1, v) + pixel(image, u + 1, v) + pixel(image, u, v - 1) + pixel(image, u, v + 1));
          m += pixel(image, u - 1, v - 1) + pixel(image, u + 1, v - 1) + pixel(image, u - 1, v + 1) +
               pixel(image, u + 1, v + 1);
          laplacian += std::abs(m);
          const double gx = pixel(image, u + 1, v) - pixel(image, u - 1, v);
          const double gy = pixel(image, u, v + 1) - pixel(image, u, v - 1);
          gradient += gx * gx + gy * gy;
        }
      const double mean = sum / (kBlock * kBlock);
      if (clipped) continue;
      const double sigma = std::sqrt(std::numbers::pi / 2.0) * laplacian / (6.0 * kBlock * kBlock);
      const auto bin = std::min(blocks_.size() - 1, static_cast<std::size_t>(mean / bin_width));
      blocks_[bin].emplace_back(gradient, sigma);
    }
}

std::vector<NoiseBin> NoiseMeter::bins() const {
  std::vector<NoiseBin> out;
  const double bin_width = 256.0 / static_cast<double>(blocks_.size());
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    std::vector<std::pair<double, double>> blocks = blocks_[b];
    const std::size_t flat = blocks.size() / 4;
    if (flat < 5) continue;
    std::nth_element(blocks.begin(), blocks.begin() + static_cast<std::ptrdiff_t>(flat), blocks.end());
    std::vector<double> sigmas;
    for (std::size_t i = 0; i < flat; ++i) sigmas.push_back(blocks[i].second);
    std::nth_element(sigmas.begin(), sigmas.begin() + static_cast<std::ptrdiff_t>(flat / 2), sigmas.end());
    out.push_back({(static_cast<double>(b) + 0.5) * bin_width, sigmas[flat / 2], flat});
  }
  return out;
}

std::vector<double> edge_widths(const io::Image8& image) {
  constexpr int kStrong = 20;  // DN per pixel
  std::vector<double> widths;
  for (int v = 0; v < image.height; v += 2)
    for (int u = 2; u + 2 < image.width; ++u) {
      const int g = pixel(image, u + 1, v) - pixel(image, u - 1, v);
      const int left = pixel(image, u, v) - pixel(image, u - 2, v), right = pixel(image, u + 2, v) - pixel(image, u, v);
      if (std::abs(g) < kStrong || std::abs(g) < std::abs(left) || std::abs(g) <= std::abs(right)) continue;
      const int sign = g > 0 ? 1 : -1;
      // Walk to the extrema: while the intensity keeps changing in the edge's direction.
      int a = u, b = u;
      while (a > 0 && sign * (pixel(image, a, v) - pixel(image, a - 1, v)) > 0) --a;
      while (b + 1 < image.width && sign * (pixel(image, b + 1, v) - pixel(image, b, v)) > 0) ++b;
      widths.push_back(b - a);
    }
  return widths;
}

void RadialProfile::add(const io::Image8& image) {
  const double cx = (image.width - 1) / 2.0, cy = (image.height - 1) / 2.0, corner = std::hypot(cx, cy);
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u) {
      const double r = std::hypot(u - cx, v - cy) / corner;
      const auto ring = std::min(sums_.size() - 1, static_cast<std::size_t>(r * static_cast<double>(sums_.size())));
      sums_[ring] += pixel(image, u, v);
      counts_[ring] += 1.0;
    }
}

std::vector<double> RadialProfile::relative() const {
  std::vector<double> out;
  const double centre = sums_[0] / std::max(counts_[0], 1.0);
  for (std::size_t i = 0; i < sums_.size(); ++i) out.push_back(sums_[i] / std::max(counts_[i], 1.0) / centre);
  return out;
}

}  // namespace fednav::sim
