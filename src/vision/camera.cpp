// Camera checks and the undistortion remap table.
#include <fednav/core/error.hpp>
#include <fednav/vision/camera.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace fednav::vision {

namespace {

void require(bool ok, const std::string& problem) {
  if (!ok) {
    throw Error("vision: bad camera: " + problem);
  }
}

}  // namespace

void validate(const PinholeCamera& c) {
  require(c.width >= 32 && c.height >= 32,
          "image size " + std::to_string(c.width) + "x" + std::to_string(c.height) + " (need at least 32x32)");
  require(std::isfinite(c.fx) && std::isfinite(c.fy) && c.fx > 0 && c.fy > 0,
          "focal lengths fx = " + std::to_string(c.fx) + ", fy = " + std::to_string(c.fy) + " (need > 0)");
  require(std::isfinite(c.cx) && std::isfinite(c.cy) && c.cx >= 0 && c.cy >= 0 && c.cx < c.width && c.cy < c.height,
          "principal point (" + std::to_string(c.cx) + ", " + std::to_string(c.cy) + ") outside the image");
  for (double d : c.distortion) {
    require(std::isfinite(d), "non-finite distortion coefficient");
  }
  // The radial factor 1 + k1 r² + k2 r⁴ must stay positive and r·factor increasing up to the
  // image corner, else the distortion folds the image and cannot be inverted.
  const double xmax = std::max(c.cx, c.width - c.cx) / c.fx, ymax = std::max(c.cy, c.height - c.cy) / c.fy;
  const double rmax = std::hypot(xmax, ymax);
  const double k1 = c.distortion[0], k2 = c.distortion[1];
  for (int i = 1; i <= 50; ++i) {
    const double r = rmax * i / 50.0, r2 = r * r;
    const double derivative = 1 + 3 * k1 * r2 + 5 * k2 * r2 * r2;  // d(r·factor)/dr
    require(1 + k1 * r2 + k2 * r2 * r2 > 0.1 && derivative > 0.05,
            "distortion k1 = " + std::to_string(k1) + ", k2 = " + std::to_string(k2) + " folds the image");
  }
}

Eigen::Vector2d distort(const PinholeCamera& c, const Eigen::Vector2d& xy) {
  const double x = xy.x(), y = xy.y(), r2 = x * x + y * y;
  const auto& [k1, k2, p1, p2] = c.distortion;
  const double radial = 1 + k1 * r2 + k2 * r2 * r2;
  return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x), y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
}

Undistorter::Undistorter(const PinholeCamera& camera) : camera_(camera) {
  validate(camera);
  identity_ = std::all_of(camera.distortion.begin(), camera.distortion.end(), [](double d) { return d == 0.0; });
  if (identity_) {
    return;
  }
  const std::size_t n = static_cast<std::size_t>(camera.width) * camera.height;
  map_x_.resize(n);
  map_y_.resize(n);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector2d xy((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy);
      const Eigen::Vector2d d = distort(camera, xy);
      const std::size_t i = static_cast<std::size_t>(v) * camera.width + u;
      map_x_[i] = static_cast<float>(camera.fx * d.x() + camera.cx);
      map_y_[i] = static_cast<float>(camera.fy * d.y() + camera.cy);
    }
  }
}

ImageF Undistorter::apply(const CameraFrame& frame) const {
  const int w = camera_.width, h = camera_.height;
  if (frame.width != w || frame.height != h) {
    throw Error("vision: frame of " + std::to_string(frame.width) + "x" + std::to_string(frame.height) + " px for a " +
                std::to_string(w) + "x" + std::to_string(h) + " camera");
  }
  const std::size_t n = static_cast<std::size_t>(w) * h;
  if (frame.pixels.size() != n) {
    throw Error("vision: frame buffer of " + std::to_string(frame.pixels.size()) + " bytes, expected " +
                std::to_string(n));
  }
  ImageF out;
  out.width = w;
  out.height = h;
  out.data.resize(n);
  if (identity_) {
    std::transform(frame.pixels.begin(), frame.pixels.end(), out.data.begin(),
                   [](std::uint8_t p) { return static_cast<float>(p); });
    return out;
  }
  const std::uint8_t* src = frame.pixels.data();
  for (std::size_t i = 0; i < n; ++i) {
    const float x = std::clamp(map_x_[i], 0.0f, static_cast<float>(w) - 1.001f);
    const float y = std::clamp(map_y_[i], 0.0f, static_cast<float>(h) - 1.001f);
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
    const float dx = x - static_cast<float>(x0), dy = y - static_cast<float>(y0);
    const std::uint8_t* p = src + static_cast<std::size_t>(y0) * w + x0;
    out.data[i] = (1 - dy) * ((1 - dx) * p[0] + dx * p[1]) + dy * ((1 - dx) * p[w] + dx * p[w + 1]);
  }
  return out;
}

}  // namespace fednav::vision
