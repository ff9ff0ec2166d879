#pragma once
/// @file
/// Photometric calibration of a camera, as DSO uses it (Engel, Usenko, Cremers, "A Photometrically
/// Calibrated Benchmark For Monocular Visual Odometry", 2016, eq. 1: I = G(t · V(x) · B(x))): the
/// inverse response G⁻¹ of the 256 grey levels, the vignette V and each frame's exposure time t.
/// correct() turns a recorded frame into the irradiance B' = G⁻¹(I) / (V · t), scaled back to
/// grey levels 0..255 (×255 / G⁻¹(255), × the reference exposure), so that both odometries see
/// brightness that no longer changes with the exposure or towards the image corners.

#include <fednav/core/sensor_data.hpp>

#include <optional>
#include <string>
#include <vector>

namespace fednav::vision {

/// A camera's response, vignette and exposure handling. Any part may be absent: an empty response
/// is linear, an empty vignette is flat, a frame with exposure 0 is not rescaled.
class PhotometricCalibration {
 public:
  /// `inverse_response`: G⁻¹ of grey levels 0..255, 256 values increasing (not necessarily
  /// strictly at the ends), G⁻¹(255) > G⁻¹(0), any unit (TUM mono's pcalib.txt); or empty.
  /// `vignette`: width · height attenuations, row-major, finite, ≥ 0, max > 0 (normalised here to a
  /// maximum of 1; pixels below 1e-3 of it are left uncorrected); or empty. Throws fednav::Error
  /// naming the problem.
  PhotometricCalibration(std::vector<double> inverse_response, std::vector<float> vignette, int width, int height);

  /// Whether `frame` is a frame this calibration can correct (its vignette's size, when there is one);
  /// otherwise why not.
  [[nodiscard]] std::optional<std::string> mismatch(const CameraFrame& frame) const;

  /// The corrected frame (same time, size and exposure). Frames with an exposure are scaled to the
  /// first such frame's exposure (the reference), which keeps the grey levels of a normally lit
  /// image in range; values beyond 255 saturate. Throws fednav::Error when mismatch() is not empty.
  [[nodiscard]] CameraFrame correct(const CameraFrame& frame);

  [[nodiscard]] bool has_response() const { return !response_.empty(); }
  [[nodiscard]] bool has_vignette() const { return !inverse_vignette_.empty(); }
  /// s, the reference exposure, 0 until a frame with an exposure was corrected.
  [[nodiscard]] double reference_exposure() const { return reference_exposure_; }

 private:
  std::vector<float> response_;          // 256 values, G⁻¹ scaled to 0..255
  std::vector<float> inverse_vignette_;  // 1 / V per pixel
  int width_ = 0, height_ = 0;
  double reference_exposure_ = 0.0;
};

}  // namespace fednav::vision
