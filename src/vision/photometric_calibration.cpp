// Photometric correction of a frame: B' = G⁻¹(I) / (V · t), in grey levels (DSO's
// PhotometricUndistorter, without its float output: both odometries take 8-bit frames).
#include <fednav/core/error.hpp>
#include <fednav/vision/photometric_calibration.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace fednav::vision {
namespace {

constexpr std::size_t kLevels = 256;
constexpr float kMinVignette = 1e-3f;  // of the maximum: darker pixels carry no signal to restore

std::vector<float> scaled_response(const std::vector<double>& g) {
  if (g.empty()) return {};
  if (g.size() != kLevels)
    throw Error("photometric calibration: the inverse response has " + std::to_string(g.size()) +
                " values, expected 256 (one per grey level)");
  for (std::size_t i = 0; i < kLevels; ++i) {
    if (!std::isfinite(g[i]))
      throw Error("photometric calibration: inverse response value " + std::to_string(i) + " is not finite");
    if (i > 0 && g[i] < g[i - 1])
      throw Error("photometric calibration: the inverse response is not monotonic (value " + std::to_string(i) +
                  " < value " + std::to_string(i - 1) + ")");
  }
  if (!(g.back() > g.front())) throw Error("photometric calibration: the inverse response is constant");
  std::vector<float> out(kLevels);
  // Offset and range to 0..255: an affine change of G⁻¹ is absorbed by the odometry's affine
  // brightness model, so only its shape matters.
  for (std::size_t i = 0; i < kLevels; ++i)
    out[i] = static_cast<float>(255.0 * (g[i] - g.front()) / (g.back() - g.front()));
  return out;
}

std::vector<float> inverted_vignette(const std::vector<float>& v, int width, int height) {
  if (v.empty()) return {};
  if (width < 1 || height < 1 || v.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw Error("photometric calibration: the vignette has " + std::to_string(v.size()) + " values, expected " +
                std::to_string(width) + "x" + std::to_string(height));
  float top = 0.0f;
  for (const float x : v) {
    if (!std::isfinite(x) || x < 0.0f)
      throw Error("photometric calibration: a vignette value is negative or not finite");
    top = std::max(top, x);
  }
  if (!(top > 0.0f)) throw Error("photometric calibration: the vignette is black");
  std::vector<float> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] / top >= kMinVignette ? top / v[i] : 1.0f;
  return out;
}

}  // namespace

PhotometricCalibration::PhotometricCalibration(std::vector<double> inverse_response, std::vector<float> vignette,
                                               int width, int height)
    : response_(scaled_response(inverse_response)),
      inverse_vignette_(inverted_vignette(vignette, width, height)),
      width_(width),
      height_(height) {}

std::optional<std::string> PhotometricCalibration::mismatch(const CameraFrame& frame) const {
  const std::size_t n =
      static_cast<std::size_t>(std::max(frame.width, 0)) * static_cast<std::size_t>(std::max(frame.height, 0));
  if (frame.pixels.size() != n || n == 0)
    return "frame of " + std::to_string(frame.pixels.size()) + " bytes is not " + std::to_string(frame.width) + "x" +
           std::to_string(frame.height);
  if (has_vignette() && (frame.width != width_ || frame.height != height_))
    return "the vignette is " + std::to_string(width_) + "x" + std::to_string(height_) + ", the frame " +
           std::to_string(frame.width) + "x" + std::to_string(frame.height);
  if (!std::isfinite(frame.exposure) || frame.exposure < 0.0)
    return "exposure time " + std::to_string(frame.exposure) + " s is not a positive number";
  return std::nullopt;
}

CameraFrame PhotometricCalibration::correct(const CameraFrame& frame) {
  if (const auto why = mismatch(frame)) throw Error("photometric calibration: " + *why);
  if (frame.exposure > 0.0 && reference_exposure_ == 0.0) reference_exposure_ = frame.exposure;
  const float gain = frame.exposure > 0.0 ? static_cast<float>(reference_exposure_ / frame.exposure) : 1.0f;
  CameraFrame out = frame;
  for (std::size_t i = 0; i < frame.pixels.size(); ++i) {
    const std::uint8_t I = frame.pixels[i];
    float b = (has_response() ? response_[I] : static_cast<float>(I)) * gain;
    if (has_vignette()) b *= inverse_vignette_[i];
    out.pixels[i] = static_cast<std::uint8_t>(std::lround(std::clamp(b, 0.0f, 255.0f)));
  }
  return out;
}

}  // namespace fednav::vision
