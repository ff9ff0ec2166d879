#include <fednav/sim/camera_renderer.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace fednav::sim {
namespace {
constexpr std::size_t kNoiseTable = 1 << 20;

// Bilinear sample of a w×h image at (x, y), clamped to the border.
float bilinear(const std::vector<float>& image, int w, int h, double x, double y) {
  x = std::clamp(x, 0.0, w - 1.0);
  y = std::clamp(y, 0.0, h - 1.0);
  const int x0 = std::min(static_cast<int>(x), w - 2), y0 = std::min(static_cast<int>(y), h - 2);
  const auto fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float* row = image.data() + static_cast<std::size_t>(y0) * w + x0;
  const float top = row[0] + fx * (row[1] - row[0]);
  const float bottom = row[w] + fx * (row[w + 1] - row[w]);
  return top + fy * (bottom - top);
}

}  // namespace

CameraRenderer::CameraRenderer(const World& world, const RayCaster& caster, const TextureBank& textures,
                               const io::CameraInfo& camera, const CameraRenderConfig& config, std::uint64_t seed)
    : world_(world),
      caster_(caster),
      textures_(textures),
      model_(camera),
      config_(config),
      rng_(seed, 303),
      exposure_product_(config.exposure_time) {
  const int w = camera.width, h = camera.height, b = std::max(1, config_.block);
  // Ray grid padded to whole blocks plus one (block corners may lie just outside the image).
  grid_w_ = (w + b - 1) / b * b + 1;
  grid_h_ = (h + b - 1) / b * b + 1;
  rays_camera_.resize(static_cast<std::size_t>(grid_w_) * grid_h_);
  for (int v = 0; v < grid_h_; ++v)
    for (int u = 0; u < grid_w_; ++u)
      rays_camera_[static_cast<std::size_t>(v) * grid_w_ + u] = model_.unproject({u, v}).cast<float>();
  // Vignetting with the shape of the cos⁴ law of the ray's angle θ to the optical axis, scaled to
  // lose `vignetting` at the darkest pixel (a real lens loses less than the bare cos⁴ law).
  vignette_.resize(static_cast<std::size_t>(w) * h);
  double darkest = 1e-12;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double c = rays_camera_[static_cast<std::size_t>(v) * grid_w_ + u].z();
      vignette_[static_cast<std::size_t>(v) * w + u] = static_cast<float>(1.0 - c * c * c * c);
      darkest = std::max(darkest, 1.0 - c * c * c * c);
    }
  for (float& x : vignette_) x = static_cast<float>(1.0 - config_.vignetting * x / darkest);
  const Eigen::Vector3d l = config_.light_direction.normalized();
  for (const Face& f : world.faces) {
    face_light_.push_back(
        static_cast<float>(config_.ambient + (1.0 - config_.ambient) * std::max(0.0, f.normal.dot(l))));
  }
  // Half of the normalised Gaussian of the ISP smoothing, out to 2.5 σ.
  if (config_.isp_blur > 0.0) {
    const int radius = std::max(1, static_cast<int>(std::ceil(2.5 * config_.isp_blur)));
    double total = 0.0;
    for (int k = 0; k <= radius; ++k) {
      kernel_.push_back(static_cast<float>(std::exp(-0.5 * k * k / (config_.isp_blur * config_.isp_blur))));
      total += (k == 0 ? 1.0 : 2.0) * kernel_.back();
    }
    for (float& k : kernel_) k = static_cast<float>(k / total);
  }
  noise_table_.resize(kNoiseTable);
  for (float& n : noise_table_) n = static_cast<float>(rng_.normal());
  phase1_ = 2 * std::numbers::pi * rng_.uniform();
  phase2_ = 2 * std::numbers::pi * rng_.uniform();
}

float CameraRenderer::shade(int face, const Eigen::Vector3d& p, double distance, const Eigen::Vector3d& dir) const {
  const Face& f = world_.faces[static_cast<std::size_t>(face)];
  const double cosine = std::max(std::abs(f.normal.dot(dir)), 0.2);
  const double footprint = distance / (model_.info().fx * cosine);
  return textures_.reflectance(face, f.uv(p), footprint) * face_light_[static_cast<std::size_t>(face)];
}

const CameraRenderer::RowPose& CameraRenderer::row_pose(const std::vector<RowPose>& rows, int v) {
  return rows[std::min<std::size_t>(rows.size() - 1, static_cast<std::size_t>(v))];
}

Eigen::Vector3d CameraRenderer::world_ray(const std::vector<RowPose>& rows, int u, int v) const {
  return row_pose(rows, v).R * rays_camera_[static_cast<std::size_t>(v) * grid_w_ + u].cast<double>();
}

int CameraRenderer::face_at(const std::vector<RowPose>& rows, int u, int v) {
  int& f = face_cache_[static_cast<std::size_t>(v) * grid_w_ + u];
  if (f == -2) {
    ++rays_;
    const auto hit = caster_.intersect(row_pose(rows, v).o, world_ray(rows, u, v), 1e3);
    f = hit ? hit->face : -1;
  }
  return f;
}

void CameraRenderer::fill_pixel(const std::vector<RowPose>& rows, int u, int v, int face,
                                std::vector<float>& radiance) {
  float value = 0.0F;
  double range = std::numeric_limits<double>::infinity();
  if (face >= 0) {
    const Face& f = world_.faces[static_cast<std::size_t>(face)];
    const Eigen::Vector3d o = row_pose(rows, v).o, d = world_ray(rows, u, v);
    const double denominator = f.normal.dot(d);
    const double s = std::abs(denominator) > 1e-9 ? (f.offset - f.normal.dot(o)) / denominator : -1.0;
    if (s > 0.0) {
      value = shade(face, o + s * d, s, d);
      range = s;
    }
  }
  const std::size_t i = static_cast<std::size_t>(v) * model_.info().width + u;
  radiance[i] = value;
  range_[i] = static_cast<float>(range);
}

void CameraRenderer::render_block(const std::vector<RowPose>& rows, int u0, int v0, int size,
                                  std::vector<float>& radiance) {
  const int w = model_.info().width, h = model_.info().height;
  if (u0 >= w || v0 >= h) return;
  const int f = face_at(rows, u0, v0);
  if (size == 1) {
    fill_pixel(rows, u0, v0, f, radiance);
    return;
  }
  if (f == face_at(rows, u0 + size, v0) && f == face_at(rows, u0, v0 + size) &&
      f == face_at(rows, u0 + size, v0 + size)) {
    for (int v = v0; v < std::min(v0 + size, h); ++v)
      for (int u = u0; u < std::min(u0 + size, w); ++u) fill_pixel(rows, u, v, f, radiance);
    return;
  }
  const int half = size / 2, rest = size - half;
  render_block(rows, u0, v0, half, radiance);
  render_block(rows, u0 + half, v0, rest, radiance);
  render_block(rows, u0, v0 + half, half, radiance);
  render_block(rows, u0 + half, v0 + half, rest, radiance);
}

void CameraRenderer::render_radiance(Time t, const std::function<SE3(Time)>& T_world_camera, std::vector<float>& out) {
  const io::CameraInfo& c = model_.info();
  const int w = c.width, h = c.height, b = std::max(1, config_.block);
  std::vector<RowPose> rows;
  for (int v = 0; v < (c.line_delay > 0.0 ? h : 1); ++v) {
    const SE3 T = T_world_camera(t + v * c.line_delay);
    rows.push_back({T.rotation().matrix(), T.translation()});
  }
  // Face seen through each grid point, cast on demand (−2: not cast yet, −1: nothing).
  face_cache_.assign(rays_camera_.size(), -2);
  for (int v0 = 0; v0 < h; v0 += b)
    for (int u0 = 0; u0 < w; u0 += b) render_block(rows, u0, v0, b, out);
}

void CameraRenderer::blur_along_motion(Time t, double exposure, const std::function<SE3(Time)>& T_world_camera) {
  const io::CameraInfo& c = model_.info();
  const int w = c.width, h = c.height;
  // Camera motion over the exposure, taken at the middle row (it changes little over a readout).
  const Time middle = t + 0.5 * h * c.line_delay;
  const SE3 T_mid = T_world_camera(middle);
  const SE3 A = T_world_camera(middle - 0.5 * exposure).inverse() * T_mid;
  const SE3 B = T_world_camera(middle + 0.5 * exposure).inverse() * T_mid;
  const Eigen::Matrix3d Ra = A.rotation().matrix(), Rb = B.rotation().matrix();
  const Eigen::Vector3d ta = A.translation(), tb = B.translation();
  sample_ = radiance_;
  const int max_taps = std::max(2, config_.max_blur_taps);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const Eigen::Vector3d ray = rays_camera_[static_cast<std::size_t>(v) * grid_w_ + u].cast<double>();
      const double range = std::min(static_cast<double>(range_[i]), 1e6);
      const Eigen::Vector3d a = Ra * (range * ray) + ta, b = Rb * (range * ray) + tb;
      if (a.z() <= 0.0 || b.z() <= 0.0) continue;
      // Image motion over the exposure (pinhole: distortion changes it by a few per cent).
      const double du = c.fx * (b.x() / b.z() - a.x() / a.z()), dv = c.fy * (b.y() / b.z() - a.y() / a.z());
      const double length2 = du * du + dv * dv;  // (std::hypot is several times slower)
      if (length2 < 0.25) continue;
      const int taps = std::min(max_taps, static_cast<int>(std::ceil(std::sqrt(length2))) + 1);
      float sum = 0.0F;
      for (int k = 0; k < taps; ++k) {
        const double s = k / (taps - 1.0) - 0.5;
        sum += bilinear(sample_, w, h, u - s * du, v - s * dv);
      }
      radiance_[i] = sum / static_cast<float>(taps);
    }
}

void CameraRenderer::blur(Time t, double exposure, const std::function<SE3(Time)>& T_world_camera) {
  const std::size_t n = radiance_.size();
  const int samples = config_.blur_samples;
  if (samples > 1) {
    // Summed in double: exact for float samples, so a still camera gives the unblurred image.
    sum_.assign(n, 0.0);
    sample_.resize(n);
    for (int k = 0; k < samples; ++k) {
      render_radiance(t + exposure * (k / (samples - 1.0) - 0.5), T_world_camera, sample_);
      for (std::size_t i = 0; i < n; ++i) sum_[i] += sample_[i];
    }
    for (std::size_t i = 0; i < n; ++i) radiance_[i] = static_cast<float>(sum_[i] / samples);
  } else if (config_.motion_blur) {
    blur_along_motion(t, exposure, T_world_camera);
  }
}

void CameraRenderer::smooth(std::vector<float>& image) {
  if (kernel_.size() < 2) return;
  const int w = model_.info().width, h = model_.info().height, r = static_cast<int>(kernel_.size()) - 1;
  smoothed_.resize(image.size());
  // Separable, borders clamped: rows into smoothed_ (clamping only near the ends), then whole rows
  // of smoothed_ weighted back into image (a loop the compiler vectorises).
  for (int v = 0; v < h; ++v) {
    const float* in = image.data() + static_cast<std::size_t>(v) * w;
    float* out = smoothed_.data() + static_cast<std::size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      float sum = kernel_[0] * in[u];
      if (u >= r && u + r < w) {
        for (int k = 1; k <= r; ++k) sum += kernel_[k] * (in[u - k] + in[u + k]);
      } else {
        for (int k = 1; k <= r; ++k) sum += kernel_[k] * (in[std::max(u - k, 0)] + in[std::min(u + k, w - 1)]);
      }
      out[u] = sum;
    }
  }
  const auto row = [&](int v) { return smoothed_.data() + static_cast<std::size_t>(std::clamp(v, 0, h - 1)) * w; };
  for (int v = 0; v < h; ++v) {
    float* out = image.data() + static_cast<std::size_t>(v) * w;
    const float* centre = row(v);
    for (int u = 0; u < w; ++u) out[u] = kernel_[0] * centre[u];
    for (int k = 1; k <= r; ++k) {
      const float* above = row(v - k);
      const float* below = row(v + k);
      const float weight = kernel_[k];
      for (int u = 0; u < w; ++u) out[u] += weight * (above[u] + below[u]);
    }
  }
}

double CameraRenderer::noise_sigma(double dn, double gain) const {
  if (!config_.noise || config_.full_well <= 0.0) return 0.0;
  const double electrons_per_dn = config_.full_well / 255.0;  // at gain 1
  const double read = gain * config_.read_noise / electrons_per_dn;
  return std::sqrt(std::max(dn, 0.0) * gain / electrons_per_dn + read * read);
}

void CameraRenderer::adjust_exposure(const CameraFrame& frame) {
  const AutoExposureConfig& ae = config_.auto_exposure;
  if (!ae.enabled) return;
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < frame.pixels.size(); i += 7, ++count) sum += frame.pixels[i];
  const double mean = std::max(1.0, sum / static_cast<double>(std::max<std::size_t>(count, 1))) / 255.0;
  const double error = std::log(ae.target / mean);
  if (std::abs(error) < std::log1p(ae.dead_band)) return;
  exposure_product_ =
      std::clamp(exposure_product_ * std::exp(ae.rate * error), ae.min_exposure, ae.max_exposure * ae.max_gain);
}

CameraFrame CameraRenderer::render(Time t, const std::function<SE3(Time)>& T_world_camera) {
  const io::CameraInfo& c = model_.info();
  const std::size_t n = static_cast<std::size_t>(c.width) * c.height;
  rays_ = 0;
  const AutoExposureConfig& ae = config_.auto_exposure;
  last_exposure_ = ae.enabled ? std::min(exposure_product_, ae.max_exposure) : config_.exposure_time;
  last_gain_ = ae.enabled ? std::clamp(exposure_product_ / last_exposure_, 1.0, ae.max_gain) : 1.0;
  radiance_.resize(n);
  range_.resize(n);
  render_radiance(t, T_world_camera, radiance_);
  blur(t, last_exposure_, T_world_camera);
  // Slow lighting changes: two incommensurate sinusoids with per-seed phases.
  const double lighting =
      1.0 + config_.exposure_variation * (0.6 * std::sin(2 * std::numbers::pi * t / 23.0 + phase1_) +
                                          0.4 * std::sin(2 * std::numbers::pi * t / 7.3 + phase2_));
  const auto scale = static_cast<float>(config_.gain * lighting * last_exposure_ / config_.exposure_time * last_gain_);
  // σ² = a·DN + b: shot noise grows with the signal, read noise does not (noise_sigma()).
  const double read = noise_sigma(0.0, last_gain_);
  const auto a = static_cast<float>(noise_sigma(1.0, last_gain_) * noise_sigma(1.0, last_gain_) - read * read);
  const auto b = static_cast<float>(read * read);
  const std::size_t start = rng_.bits() % kNoiseTable;
  CameraFrame frame;
  frame.time = t;
  frame.width = c.width;
  frame.height = c.height;
  frame.pixels.resize(n);
  sample_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float mean = scale * radiance_[i] * vignette_[i];
    const float value = mean + std::sqrt(a * std::max(mean, 0.0F) + b) * noise_table_[(start + i * 7) % kNoiseTable];
    sample_[i] = std::clamp(value, 0.0F, 255.0F);  // the ADC saturates before any processing
  }
  smooth(sample_);
  for (std::size_t i = 0; i < n; ++i) frame.pixels[i] = static_cast<std::uint8_t>(sample_[i] + 0.5F);
  adjust_exposure(frame);
  return frame;
}

}  // namespace fednav::sim
