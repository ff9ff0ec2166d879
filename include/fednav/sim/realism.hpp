#pragma once
/// @file
/// Statistics that put a simulated sensor beside a real one (docs/sim.md, "Simulated against
/// real"): the same estimator runs on the simulated and on the recorded data.
///
/// - Allan deviation (overlapping estimator, IEEE Std 952-1997 annex C) of an IMU rate series and
///   the noise figures read off it: white noise N = σ(τ)·√τ on the −½ slope, bias random walk
///   K = σ(τ)·√(3/τ) on the +½ slope, bias instability B = min σ / 0.664.
/// - Image noise σ against brightness: Immerkær's Laplacian-difference estimator ("Fast noise
///   variance estimation", CVIU 1996) per 8×8 block, blocks binned by mean brightness, the flattest
///   quarter of each bin (least texture) kept.
/// - Blur: the mean width of strong vertical edges (Marziliano et al., "A no-reference perceptual
///   blur metric", ICIP 2002): from the edge pixel along the row to the intensity extrema on both
///   sides.
/// - Vignetting: the mean brightness in rings of the radius, relative to the centre.

#include <fednav/io/image_png.hpp>

#include <cstddef>
#include <vector>

namespace fednav::sim {

/// One point of an Allan deviation curve.
struct AllanPoint {
  double tau = 0.0;        ///< s
  double deviation = 0.0;  ///< unit of the series
};

/// Overlapping Allan deviation of `x` sampled at `rate_hz`, at cluster times spaced
/// `per_decade` to a decade, up to a tenth of the series.
[[nodiscard]] std::vector<AllanPoint> allan_deviation(const std::vector<double>& x, double rate_hz,
                                                      int per_decade = 10);

/// Noise figures read off an Allan deviation curve.
struct AllanFigures {
  double noise_density = 0.0;     ///< unit·√s (= unit/√Hz): σ(τ)·√τ at the shortest τ
  double random_walk = 0.0;       ///< unit/√s: max over the longest decade of σ(τ)·√(3/τ)
  double bias_instability = 0.0;  ///< unit: the curve's minimum / 0.664
};
[[nodiscard]] AllanFigures allan_figures(const std::vector<AllanPoint>& curve);

/// Noise σ (DN) of the flat parts of the images whose 8×8 block means fall in one bin.
struct NoiseBin {
  double brightness = 0.0;  ///< DN, middle of the bin
  double sigma = 0.0;       ///< DN
  std::size_t blocks = 0;   ///< blocks the estimate comes from (the flattest quarter of the bin)
};

/// Collects the blocks of grey images and gives σ per brightness bin.
class NoiseMeter {
 public:
  explicit NoiseMeter(int bins = 8) : blocks_(static_cast<std::size_t>(bins)) {}
  void add(const io::Image8& image);
  /// Per non-empty bin: the median σ of its flattest quarter of blocks (by gradient energy).
  [[nodiscard]] std::vector<NoiseBin> bins() const;

 private:
  std::vector<std::vector<std::pair<double, double>>> blocks_;  // per bin: (gradient energy, σ)
};

/// Widths (px) of the strong vertical edges of a grey image, on every second row: where the
/// central difference along the row is ≥ 20 DN and a local maximum (the last of a run of equal
/// ones), the distance between the intensity extrema on either side.
[[nodiscard]] std::vector<double> edge_widths(const io::Image8& image);

/// Mean brightness against the radius, over grey images of one size.
class RadialProfile {
 public:
  explicit RadialProfile(int rings = 8) : sums_(static_cast<std::size_t>(rings)), counts_(sums_.size()) {}
  void add(const io::Image8& image);
  /// Mean of each ring (centre to corner) over that of the central ring.
  [[nodiscard]] std::vector<double> relative() const;

 private:
  std::vector<double> sums_, counts_;
};

}  // namespace fednav::sim
