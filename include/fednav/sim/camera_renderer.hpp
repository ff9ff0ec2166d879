#pragma once
/// @file
/// Renders 8-bit grey camera frames of a textured world by ray casting.
///
/// Shading: reflectance (sim/texture.hpp) × (ambient + (1 − ambient)·max(0, n·l)) with one
/// distant light direction l, so that each flat white wall is nearly uniform, as under diffuse
/// office lighting, times slow lighting changes. Image formation then follows a CMOS camera
/// (docs/sim.md has each effect beside its real counterpart):
/// - rolling shutter: row r is exposed at t + r·line_delay (io::CameraInfo; 0 = global shutter);
/// - auto-exposure: exposure time, then analogue gain, follow the mean brightness of the previous
///   frame with a lag, so that the image brightens or darkens over a few frames after the view
///   changes from a dark to a bright area;
/// - motion blur over the exposure time: each pixel averages the rendered image along its own
///   image-space motion during the exposure (from its depth and the camera motion), or, for
///   `blur_samples` > 1, the average of that many renders (exact, that many times slower);
/// - cos⁴-shaped vignetting; shot noise (Poisson, from the full-well capacity) plus read noise,
///   both amplified by the analogue gain; clipping;
/// - the smoothing of a colour camera's image processing (demosaicing, noise reduction): a
///   Gaussian of `isp_blur` px over the noisy image; rounding to 8 bits.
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

/// Auto-exposure as UVC and industrial cameras run it: after each frame the exposure (time ×
/// analogue gain) moves a share `rate` of the way, in log brightness, towards the value that would
/// have given the `target` mean; the exposure time grows first (up to `max_exposure`), then the
/// gain. The change takes effect with the next frame, so a brightness step settles over ~1/rate
/// frames (≈ 0.3 s at the defaults, as a webcam's AE).
struct AutoExposureConfig {
  bool enabled = true;          ///< false: fixed exposure_time and gain 1
  double target = 0.45;         ///< mean brightness aimed at, share of 255 (UVC default ~ 0.4–0.5)
  double rate = 0.3;            ///< share of the log-brightness error corrected per frame, 0..1
  double dead_band = 0.04;      ///< relative brightness error left alone (no hunting on noise)
  double min_exposure = 50e-6;  ///< s
  double max_exposure = 0.030;  ///< s, below the 33 ms frame period
  double max_gain = 8.0;        ///< analogue gain once the exposure time is at its longest
};

/// Image formation settings.
struct CameraRenderConfig {
  double ambient = 0.75;                           ///< share of light coming from everywhere, 0..1 (higher → flatter)
  Eigen::Vector3d light_direction{0.3, 0.5, 0.8};  ///< towards the light, world frame
  double gain = 250.0;                             ///< DN for radiance 1 at `exposure_time` and analogue gain 1
  double exposure_time = 0.008;                    ///< s: the fixed exposure, or auto-exposure's first one
  double exposure_variation = 0.05;                ///< relative amplitude of slow lighting changes (0 = fixed)
  AutoExposureConfig auto_exposure;
  bool motion_blur = true;    ///< blur over the exposure time along the image motion
  int max_blur_taps = 16;     ///< samples along the longest motion (longer: coarser)
  int blur_samples = 1;       ///< > 1: blur by averaging this many renders instead
  bool noise = true;          ///< false: no shot or read noise
  double full_well = 5000.0;  ///< e⁻ at 255 DN and gain 1 (sets the shot noise)
  double read_noise = 10.0;   ///< e⁻ rms before the analogue gain
  double vignetting = 0.2;    ///< relative brightness loss at the corners (cos⁴ shape)
  double isp_blur = 0.8;      ///< px, σ of the image processing's smoothing (0 = a raw sensor)
  int block = 8;              ///< px, block size of the corner-ray speed-up (1 = every pixel)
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
  /// Exposure time (s) and analogue gain of the last frame.
  [[nodiscard]] double exposure_time() const { return last_exposure_; }
  [[nodiscard]] double analogue_gain() const { return last_gain_; }
  /// Noise σ (DN) of a pixel of mean value `dn` at analogue gain `gain`: shot and read noise.
  [[nodiscard]] double noise_sigma(double dn, double gain) const;

 private:
  /// The camera pose of each image row (one pose for a global shutter), in the world frame.
  struct RowPose {
    Eigen::Matrix3d R;
    Eigen::Vector3d o;
  };
  void render_radiance(Time t, const std::function<SE3(Time)>& T_world_camera, std::vector<float>& radiance);
  /// Blur over the exposure `exposure` around t: renders averaged, or along the image motion.
  void blur(Time t, double exposure, const std::function<SE3(Time)>& T_world_camera);
  /// radiance_ smeared along each pixel's image motion during the exposure (from range_).
  void blur_along_motion(Time t, double exposure, const std::function<SE3(Time)>& T_world_camera);
  /// The image processing's Gaussian smoothing, in place.
  void smooth(std::vector<float>& image);
  /// Exposure time and gain of the next frame from the mean of this one (auto-exposure).
  void adjust_exposure(const CameraFrame& frame);
  [[nodiscard]] float shade(int face, const Eigen::Vector3d& p, double distance, const Eigen::Vector3d& dir) const;
  /// The pose of row v (the last one for rows beyond the list).
  [[nodiscard]] static const RowPose& row_pose(const std::vector<RowPose>& rows, int v);
  /// The world ray through grid point (u, v).
  [[nodiscard]] Eigen::Vector3d world_ray(const std::vector<RowPose>& rows, int u, int v) const;
  /// The face seen through grid point (u, v), cast on demand into face_cache_ (−1: nothing).
  int face_at(const std::vector<RowPose>& rows, int u, int v);
  /// Radiance of pixel (u, v), known to see `face`, from the intersection with its plane; its
  /// range along the ray goes to range_.
  void fill_pixel(const std::vector<RowPose>& rows, int u, int v, int face, std::vector<float>& radiance);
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
  std::vector<float> kernel_;                                // ISP smoothing, centre tap first
  std::vector<float> radiance_, sample_, range_, smoothed_;  // reused buffers
  std::vector<double> sum_;                                  // motion blur accumulator
  Rng rng_;
  double phase1_, phase2_;
  double exposure_product_;  // s: exposure time × analogue gain of the next frame
  double last_exposure_ = 0.0, last_gain_ = 1.0;
  std::size_t rays_ = 0;
};

}  // namespace fednav::sim
