#pragma once
/// @file
/// Renders 8-bit grey camera frames of a textured world by ray casting.
///
/// Shading: reflectance (sim/texture.hpp) × (ambient + (1 − ambient)·max(0, n·l)) with one
/// distant light direction l, so that each flat white wall is nearly uniform, as under diffuse
/// office lighting; then exposure gain (slowly varying), vignetting, Gaussian noise, rounding.
/// Optional rolling shutter (row r is exposed at t + r·line_delay), motion blur (the average of
/// `blur_samples` renders over the exposure time).
///
/// Speed: rays are cast only at the corners of `block`×`block` pixel blocks; where the four corners
/// hit the same planar face, the pixels inside are intersected with that face's plane directly
/// (exact for convex faces unless a thinner object hides inside the block); other blocks are split
/// in four, recursively, down to single pixels.

#include <fednav/core/se3.hpp>
#include <fednav/core/sensor_data.hpp>
#include <fednav/sim/camera_model.hpp>
#include <fednav/sim/random.hpp>
#include <fednav/sim/ray_caster.hpp>
#include <fednav/sim/texture.hpp>
#include <fednav/sim/world.hpp>

#include <cstdint>
#include <functional>
#include <vector>

namespace fednav::sim {

/// Image formation settings.
struct CameraRenderConfig {
  double ambient = 0.75;                           ///< share of light coming from everywhere, 0..1 (higher → flatter)
  Eigen::Vector3d light_direction{0.3, 0.5, 0.8};  ///< towards the light, world frame
  double gain = 250.0;                             ///< DN for radiance 1
  double exposure_variation = 0.05;                ///< relative amplitude of slow exposure changes (0 = fixed)
  double noise_sigma = 1.5;                        ///< DN, Gaussian image noise (0 = none)
  double vignetting = 0.2;                         ///< relative brightness loss at the corners
  int blur_samples = 1;                            ///< > 1: motion blur over `exposure_time`
  double exposure_time = 0.008;                    ///< s
  int block = 8;                                   ///< px, block size of the corner-ray speed-up (1 = every pixel)
};

/// Renders the frames of one camera.
class CameraRenderer {
 public:
  /// The world, caster and textures must outlive the renderer.
  CameraRenderer(const World& world, const RayCaster& caster, const TextureBank& textures, const io::CameraInfo& camera,
                 const CameraRenderConfig& config, std::uint64_t seed);

  /// The frame exposed at t (first row; rolling shutter per camera.line_delay); `T_world_camera`
  /// gives the camera pose at any time.
  [[nodiscard]] CameraFrame render(Time t, const std::function<SE3(Time)>& T_world_camera);

  /// Rays cast for the last frame (for the benchmark).
  [[nodiscard]] std::size_t rays_cast() const { return rays_; }

 private:
  /// The camera pose of each image row (one pose for a global shutter), in the world frame.
  struct RowPose {
    Eigen::Matrix3d R;
    Eigen::Vector3d o;
  };
  void render_radiance(Time t, const std::function<SE3(Time)>& T_world_camera, std::vector<float>& radiance);
  [[nodiscard]] float shade(int face, const Eigen::Vector3d& p, double distance, const Eigen::Vector3d& dir) const;
  /// The pose of row v (the last one for rows beyond the list).
  [[nodiscard]] static const RowPose& row_pose(const std::vector<RowPose>& rows, int v);
  /// The world ray through grid point (u, v).
  [[nodiscard]] Eigen::Vector3d world_ray(const std::vector<RowPose>& rows, int u, int v) const;
  /// The face seen through grid point (u, v), cast on demand into face_cache_ (−1: nothing).
  int face_at(const std::vector<RowPose>& rows, int u, int v);
  /// Radiance of pixel (u, v), known to see `face`, from the intersection with its plane.
  void fill_pixel(const std::vector<RowPose>& rows, int u, int v, int face, std::vector<float>& radiance) const;
  /// Quadtree over a block: a block whose four corners see one face is filled from that face's
  /// plane; otherwise it is split, down to single pixels (whose own ray was cast).
  void render_block(const std::vector<RowPose>& rows, int u0, int v0, int size, std::vector<float>& radiance);

  const World& world_;
  const RayCaster& caster_;
  const TextureBank& textures_;
  PinholeRadtan model_;
  CameraRenderConfig config_;
  int grid_w_ = 0, grid_h_ = 0;
  std::vector<Eigen::Vector3f> rays_camera_;  // unit ray per grid point (pixel), camera frame
  std::vector<int> face_cache_;
  std::vector<float> vignette_;
  std::vector<float> face_light_;
  std::vector<float> noise_table_;
  std::vector<float> radiance_, sample_;  // reused buffers
  std::vector<double> sum_;               // motion blur accumulator
  Rng rng_;
  double phase1_, phase2_;
  std::size_t rays_ = 0;
};

}  // namespace fednav::sim
