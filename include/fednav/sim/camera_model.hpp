#pragma once
/// @file
/// The pinhole camera with radial-tangential distortion (OpenCV plumb-bob, k1, k2, p1, p2), camera
/// frame z forward, x right, y down:
///
///     (x, y) = (X/Z, Y/Z),  r² = x² + y²
///     x_d = x (1 + k1 r² + k2 r⁴) + 2 p1 x y + p2 (r² + 2x²)
///     y_d = y (1 + k1 r² + k2 r⁴) + p1 (r² + 2y²) + 2 p2 x y
///     u = fx x_d + cx,  v = fy y_d + cy

#include <fednav/io/sensors_yaml.hpp>

#include <Eigen/Core>

#include <optional>

namespace fednav::sim {

/// Projection and back-projection for one camera.
class PinholeRadtan {
 public:
  explicit PinholeRadtan(const io::CameraInfo& info) : info_(info) {}

  /// Pixel of a point in the camera frame; nothing when it is behind the camera or off the image.
  [[nodiscard]] std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_camera) const;
  /// Unit ray (camera frame) through a pixel, undistorted by fixed-point iteration.
  [[nodiscard]] Eigen::Vector3d unproject(const Eigen::Vector2d& pixel) const;

  /// Distortion of normalised coordinates.
  [[nodiscard]] Eigen::Vector2d distort(const Eigen::Vector2d& xy) const;
  /// Its inverse (iterative; exact to ~1e-12 for the distortions of real lenses).
  [[nodiscard]] Eigen::Vector2d undistort(const Eigen::Vector2d& xy_distorted) const;

  [[nodiscard]] const io::CameraInfo& info() const { return info_; }

 private:
  io::CameraInfo info_;
};

}  // namespace fednav::sim
