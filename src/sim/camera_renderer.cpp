#include <fednav/sim/camera_renderer.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fednav::sim {
namespace {
constexpr std::size_t kNoiseTable = 1 << 20;
}

CameraRenderer::CameraRenderer(const World& world, const RayCaster& caster, const TextureBank& textures,
                               const io::CameraInfo& camera, const CameraRenderConfig& config, std::uint64_t seed)
    : world_(world), caster_(caster), textures_(textures), model_(camera), config_(config), rng_(seed, 303) {
  const int w = camera.width, h = camera.height, b = std::max(1, config_.block);
  // Ray grid padded to whole blocks plus one (block corners may lie just outside the image).
  grid_w_ = (w + b - 1) / b * b + 1;
  grid_h_ = (h + b - 1) / b * b + 1;
  rays_camera_.resize(static_cast<std::size_t>(grid_w_) * grid_h_);
  for (int v = 0; v < grid_h_; ++v)
    for (int u = 0; u < grid_w_; ++u)
      rays_camera_[static_cast<std::size_t>(v) * grid_w_ + u] = model_.unproject({u, v}).cast<float>();
  vignette_.resize(static_cast<std::size_t>(w) * h);
  const double corner = std::hypot(w / 2.0, h / 2.0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double r = std::hypot(u - w / 2.0, v - h / 2.0) / corner;
      vignette_[static_cast<std::size_t>(v) * w + u] = static_cast<float>(1.0 - config_.vignetting * r * r);
    }
  const Eigen::Vector3d l = config_.light_direction.normalized();
  for (const Face& f : world.faces) {
    face_light_.push_back(
        static_cast<float>(config_.ambient + (1.0 - config_.ambient) * std::max(0.0, f.normal.dot(l))));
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
                                std::vector<float>& radiance) const {
  float value = 0.0F;
  if (face >= 0) {
    const Face& f = world_.faces[static_cast<std::size_t>(face)];
    const Eigen::Vector3d o = row_pose(rows, v).o, d = world_ray(rows, u, v);
    const double denominator = f.normal.dot(d);
    const double s = std::abs(denominator) > 1e-9 ? (f.offset - f.normal.dot(o)) / denominator : -1.0;
    value = s > 0.0 ? shade(face, o + s * d, s, d) : 0.0F;
  }
  radiance[static_cast<std::size_t>(v) * model_.info().width + u] = value;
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

CameraFrame CameraRenderer::render(Time t, const std::function<SE3(Time)>& T_world_camera) {
  const io::CameraInfo& c = model_.info();
  const std::size_t n = static_cast<std::size_t>(c.width) * c.height;
  rays_ = 0;
  const int samples = std::max(1, config_.blur_samples);
  radiance_.resize(n);
  if (samples == 1) {
    render_radiance(t, T_world_camera, radiance_);
  } else {
    // Summed in double: exact for float samples, so a still camera gives the unblurred image.
    sum_.assign(n, 0.0);
    sample_.resize(n);
    for (int k = 0; k < samples; ++k) {
      render_radiance(t + config_.exposure_time * (k / (samples - 1.0) - 0.5), T_world_camera, sample_);
      for (std::size_t i = 0; i < n; ++i) sum_[i] += sample_[i];
    }
    for (std::size_t i = 0; i < n; ++i) radiance_[i] = static_cast<float>(sum_[i] / samples);
  }
  // Slow exposure changes: two incommensurate sinusoids with per-seed phases.
  const double exposure =
      1.0 + config_.exposure_variation * (0.6 * std::sin(2 * std::numbers::pi * t / 23.0 + phase1_) +
                                          0.4 * std::sin(2 * std::numbers::pi * t / 7.3 + phase2_));
  const auto gain = static_cast<float>(config_.gain * exposure);
  const auto sigma = static_cast<float>(config_.noise_sigma);
  const std::size_t start = rng_.bits() % kNoiseTable;
  CameraFrame frame;
  frame.time = t;
  frame.width = c.width;
  frame.height = c.height;
  frame.pixels.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float value = gain * radiance_[i] * vignette_[i] + sigma * noise_table_[(start + i * 7) % kNoiseTable];
    frame.pixels[i] = static_cast<std::uint8_t>(std::clamp(value, 0.0F, 255.0F) + 0.5F);
  }
  return frame;
}

}  // namespace fednav::sim
