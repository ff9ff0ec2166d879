// The direct odometry's frame loop: initialisation, tracking, depth filtering, keyframes, loss.
#include "vision/photometric.hpp"
#include "vision/photometric_window.hpp"

#include <fednav/core/cpu_time.hpp>
#include <fednav/core/order_statistics.hpp>
#include <fednav/vision/camera.hpp>
#include <fednav/vision/direct_odometry.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

namespace fednav::vision {

namespace {

using detail::Affine;
using detail::Keyframe;
using detail::KeyframePoint;

// Standard deviation of the intensities of a (coarse) level.
double contrast(const PyramidLevel& level) {
  double sum = 0, sq = 0;
  for (const IntensityGradient& p : level.pixels) {
    sum += p[0];
    sq += static_cast<double>(p[0]) * p[0];
  }
  const double n = static_cast<double>(level.pixels.size());
  return std::sqrt(std::max(0.0, sq / n - (sum / n) * (sum / n)));
}

float median_idepth(const std::vector<KeyframePoint>& points) {
  std::vector<float> d;
  d.reserve(points.size());
  for (const KeyframePoint& p : points) {
    d.push_back(p.idepth);
  }
  return upper_median(std::move(d), 1.0f);
}

// The older keyframes' points in the new keyframe: a sparse inverse-depth image holding the
// best-informed point per pixel, and the median of the carried inverse depths.
struct PropagatedDepths {
  std::vector<float> depth, info;
  float median = 1.0f;
};

PropagatedDepths propagate_depths(const std::vector<const Keyframe*>& sources, const Keyframe& kf, float info_factor) {
  const PyramidLevel& L = kf.pyramid.levels[0];
  PropagatedDepths out;
  out.depth.assign(static_cast<std::size_t>(L.width) * L.height, -1.0f);
  out.info.assign(out.depth.size(), 0.0f);
  std::vector<float> propagated;
  for (const Keyframe* source : sources) {
    const SE3 T_new_old = kf.T_world_kf.inverse() * source->T_world_kf;
    const Eigen::Matrix3f R = T_new_old.rotation().matrix().cast<float>();
    const Eigen::Vector3f t = T_new_old.translation().cast<float>();
    for (const KeyframePoint& p : source->points) {
      if (p.info <= 0) {
        continue;
      }
      const Eigen::Vector3f pc = (R * p.ray + t * p.idepth) / p.idepth;  // metric point in the new frame
      if (pc.z() <= 1e-3f) {
        continue;
      }
      const int u = static_cast<int>(std::lround(L.fx * pc.x() / pc.z() + L.cx));
      const int v = static_cast<int>(std::lround(L.fy * pc.y() / pc.z() + L.cy));
      if (u < 0 || v < 0 || u >= L.width || v >= L.height) {
        continue;
      }
      const float d_new = 1.0f / pc.z();
      // σ scales with the inverse depth: info_new = info_old · (d_old / d_new)².
      const float i_new = p.info * (p.idepth / d_new) * (p.idepth / d_new) * info_factor;
      const std::size_t k = static_cast<std::size_t>(v) * L.width + u;
      if (i_new > out.info[k]) {
        out.info[k] = i_new;
        out.depth[k] = d_new;
      }
      propagated.push_back(d_new);
    }
  }
  out.median = upper_median(std::move(propagated), 1.0f);
  return out;
}

// Each new keyframe point takes the nearest carried depth within 3 px (its information falling
// with the distance), or the median carried depth with no information.
void seed_depths(std::vector<KeyframePoint>& points, const PropagatedDepths& carried, const PyramidLevel& L,
                 const DirectDepthConfig& config) {
  constexpr int kRadius = 3;
  for (KeyframePoint& p : points) {
    const int u0 = static_cast<int>(p.pixel.x()), v0 = static_cast<int>(p.pixel.y());
    float best_info = 0, best_depth = carried.median;
    int best_dist = 1 << 20;
    for (int dv = -kRadius; dv <= kRadius; ++dv) {
      for (int du = -kRadius; du <= kRadius; ++du) {
        const int u = u0 + du, v = v0 + dv;
        if (u < 0 || v < 0 || u >= L.width || v >= L.height) {
          continue;
        }
        const std::size_t k = static_cast<std::size_t>(v) * L.width + u;
        const int dist = du * du + dv * dv;
        if (carried.info[k] > 0 && dist < best_dist) {
          best_dist = dist;
          best_info = carried.info[k] / (1.0f + static_cast<float>(dist));  // farther neighbours say less
          best_depth = carried.depth[k];
        }
      }
    }
    p.idepth = best_depth;
    p.info = best_info;
    // Only depths carried over from the previous keyframe hold the scale; the others are measured
    // in this keyframe against poses that take their scale from these.
    p.anchor = detail::is_mature(p, config);
  }
}

// Why a tracking result is not accepted, or "" when it is.
std::string tracking_failure(const detail::TrackResult& r, const DirectTrackingConfig& c) {
  if (r.points < c.min_points) {
    return "too few points (" + std::to_string(r.points) + ")";
  }
  if (r.inlier_ratio < c.min_inlier_ratio) {
    return "too many outliers (" + std::to_string(static_cast<int>(100 * r.inlier_ratio)) + " % kept)";
  }
  if (std::abs(r.affine.a) > c.max_gain_change) {
    return "brightness jump (gain " + std::to_string(std::exp(r.affine.a)) + ")";
  }
  if (r.rms > c.max_rms) {
    return "residual too high (" + std::to_string(r.rms) + " grey levels)";
  }
  return {};
}

class DirectOdometry final : public VisualOdometry {
 public:
  DirectOdometry(const PinholeCamera& camera, const DirectConfig& config)
      : undistorter_(camera), config_(config), window_(config.window, config.depth) {}

  FrameResult track(const CameraFrame& frame, const std::optional<SO3>& rotation_prior) override;
  [[nodiscard]] const char* name() const override { return "direct"; }

 private:
  enum class State { empty, initializing, tracking };

  // A keyframe from a frame: selected points with idepth 1 and no information.
  [[nodiscard]] bool start_keyframe(ImagePyramid pyramid, const SE3& T_world_kf, std::string& why);
  void begin_initialisation(ImagePyramid pyramid, FrameResult& result);
  void step_initialisation(const ImagePyramid& pyramid, const SE3& T_prev_cur_guess, FrameResult& result);
  void step_tracking(const ImagePyramid& pyramid, const SE3& T_prev_cur_guess, bool rotation_known,
                     FrameResult& result);
  [[nodiscard]] bool need_keyframe(const SE3& T_cur_kf, const Affine& affine) const;
  // Makes the current frame (at T_world_cur, the last pose remembered) the keyframe and returns its
  // pose. With the window (DirectWindowConfig::enabled) it joins it, the window is optimised and
  // old keyframes leave; its depths come from the points of every older keyframe in the window
  // (DSO's tracking reference), otherwise from the previous keyframe's.
  SE3 switch_keyframe(ImagePyramid pyramid, const SE3& T_world_cur);
  void remember_pose(const SE3& T_world_cur) {
    T_world_prevprev_ = T_world_prev_;
    T_world_prev_ = T_world_cur;
  }

  Undistorter undistorter_;
  DirectConfig config_;
  State state_ = State::empty;
  std::shared_ptr<Keyframe> kf_ = std::make_shared<Keyframe>();  // the newest keyframe: the tracking reference
  detail::PhotometricWindow window_;
  SE3 T_cur_kf_;                         // latest estimate relative to the keyframe
  Affine affine_;                        // latest brightness relative to the keyframe
  SE3 T_world_prev_, T_world_prevprev_;  // constant-motion model
  SE3 T_world_last_good_;                // where a new initialisation starts
  std::optional<SO3> R_kf_cur_prior_;    // the rotation priors chained since the keyframe (none: a frame had none)
  int init_frames_ = 0;
};

bool DirectOdometry::start_keyframe(ImagePyramid pyramid, const SE3& T_world_kf, std::string& why) {
  const auto pixels = select_points(pyramid.levels[0], config_.selection);
  if (static_cast<int>(pixels.size()) < config_.init.min_points) {
    why = "too little texture (" + std::to_string(pixels.size()) + " points)";
    return false;
  }
  kf_ = std::make_shared<Keyframe>();
  kf_->pyramid = std::move(pyramid);
  kf_->T_world_kf = T_world_kf;
  const PyramidLevel& L = kf_->pyramid.levels[0];
  for (const Eigen::Vector2i& px : pixels) {
    KeyframePoint p;
    p.pixel = px.cast<float>();
    p.ray = Eigen::Vector3f((p.pixel.x() - L.cx) / L.fx, (p.pixel.y() - L.cy) / L.fy, 1.0f);
    detail::sample_reference(L, p.pixel, p.reference);
    kf_->points.push_back(p);
  }
  return true;
}

void DirectOdometry::begin_initialisation(ImagePyramid pyramid, FrameResult& result) {
  std::string why;
  if (!start_keyframe(std::move(pyramid), T_world_last_good_, why)) {
    state_ = State::empty;
    result.state = TrackingState::kLost;
    result.message = why;
    return;
  }
  state_ = State::initializing;
  window_.clear();  // a new map
  R_kf_cur_prior_ = SO3();
  init_frames_ = 0;
  T_cur_kf_ = SE3();
  affine_ = Affine{};
  T_world_prev_ = T_world_prevprev_ = T_world_last_good_;
  result.state = TrackingState::kInitialising;
  result.tracked_points = static_cast<int>(kf_->points.size());
}

void DirectOdometry::step_initialisation(const ImagePyramid& pyramid, const SE3& T_prev_cur_guess,
                                         FrameResult& result) {
  const SE3 T_world_guess = T_world_prev_ * T_prev_cur_guess;
  const detail::InitStep step = detail::initialise_step(*kf_, pyramid, T_world_guess.inverse() * kf_->T_world_kf,
                                                        affine_, config_.tracking, config_.init, config_.depth);
  ++init_frames_;
  result.tracked_points = step.good_points;
  result.residual = step.rms;
  if (step.good_points < config_.init.min_points || step.rms > config_.tracking.max_rms ||
      init_frames_ > config_.init.max_frames) {
    // The first frame does not explain this one (or never gives a baseline): start again here.
    begin_initialisation(pyramid, result);
    return;
  }
  T_cur_kf_ = step.T_cur_kf;
  affine_ = step.affine;
  remember_pose(kf_->T_world_kf * T_cur_kf_.inverse());
  if (init_frames_ < config_.init.min_frames || step.parallax < config_.init.min_parallax) {
    result.state = TrackingState::kInitialising;
    return;
  }
  // Accepted. Fix the scale: median inverse depth 1 (depths and the baseline scale together).
  const float m = median_idepth(kf_->points);
  for (KeyframePoint& p : kf_->points) {
    p.idepth /= m;
    p.info *= m * m;
    p.anchor = detail::is_mature(p, config_.depth);
  }
  T_cur_kf_.translation() *= static_cast<double>(m);
  const SE3 T_world_cur = kf_->T_world_kf * T_cur_kf_.inverse();
  T_world_prev_ = T_world_cur;
  T_world_prevprev_ = T_world_cur;  // the motion during initialisation was at another scale
  state_ = State::tracking;
  result.initialized = true;
  result.T_world_cam = T_world_cur;
  result.state = TrackingState::kTracking;
  T_world_last_good_ = T_world_cur;
  result.T_world_cam = switch_keyframe(pyramid, T_world_cur);
  result.keyframe = true;
}

bool DirectOdometry::need_keyframe(const SE3& T_cur_kf, const Affine& affine) const {
  const PyramidLevel& L = kf_->pyramid.levels[0];
  const Eigen::Matrix3f R = T_cur_kf.rotation().matrix().cast<float>();
  const Eigen::Vector3f t = T_cur_kf.translation().cast<float>();
  double flow_t = 0, flow_rt = 0;
  int visible = 0, n = 0;
  for (const KeyframePoint& p : kf_->points) {
    if (!detail::is_mature(p, config_.depth)) {
      continue;
    }
    ++n;
    const Eigen::Vector3f pt = p.ray + t * p.idepth, prt = R * p.ray + t * p.idepth;
    if (pt.z() <= 0 || prt.z() <= 0) {
      continue;
    }
    const float ut = L.fx * pt.x() / pt.z() + L.cx, vt = L.fy * pt.y() / pt.z() + L.cy;
    const float u = L.fx * prt.x() / prt.z() + L.cx, v = L.fy * prt.y() / prt.z() + L.cy;
    flow_t += std::hypot(ut - p.pixel.x(), vt - p.pixel.y());
    flow_rt += std::hypot(u - p.pixel.x(), v - p.pixel.y());
    if (L.inside(u, v, detail::kPatternMargin)) {
      ++visible;
    }
  }
  if (n < config_.tracking.min_points * 2) {
    return true;  // too few mature points left
  }
  const double size = L.width + L.height;
  return flow_t / n > config_.keyframe.translation_flow * size || flow_rt / n > config_.keyframe.total_flow * size ||
         static_cast<double>(visible) / n < config_.keyframe.min_visible ||
         std::abs(affine.a) > config_.keyframe.max_brightness_change;
}

SE3 DirectOdometry::switch_keyframe(ImagePyramid pyramid, const SE3& T_world_cur) {
  std::shared_ptr<Keyframe> old = kf_;
  std::string why;
  if (!start_keyframe(std::move(pyramid), T_world_cur, why)) {
    kf_ = std::move(old);  // keep tracking against the old keyframe
    return T_world_cur;
  }
  // affine_ is relative to the old keyframe: I_cur ≈ e^a (e^a_old I₀ + b_old) + b.
  kf_->brightness = {old->brightness.a + affine_.a, std::exp(affine_.a) * old->brightness.b + affine_.b};
  std::vector<const Keyframe*> sources{old.get()};
  if (config_.window.enabled) {
    if (window_.size() == 0) window_.add(old);
    const double sigma = config_.tracking.rotation_prior_sigma;
    window_.add(kf_, R_kf_cur_prior_, sigma > 0.0 ? std::pow(config_.tracking.photometric_sigma / sigma, 2) : 0.0);
    (void)window_.optimise(config_.window.iterations);
    window_.marginalise_old();
    // DSO's tracking reference: the points of every keyframe in the window.
    sources.clear();
    for (std::size_t i = 0; i + 1 < window_.size(); ++i) sources.push_back(&window_.frame(i));
  }
  seed_depths(kf_->points, propagate_depths(sources, *kf_, config_.depth.propagated_info_factor),
              kf_->pyramid.levels[0], config_.depth);
  T_cur_kf_ = SE3();
  affine_ = Affine{};
  R_kf_cur_prior_ = SO3();
  // The motion model moves with the optimised pose of this frame (the newest keyframe).
  const SE3 correction = kf_->T_world_kf * T_world_cur.inverse();
  T_world_prev_ = correction * T_world_prev_;
  T_world_prevprev_ = correction * T_world_prevprev_;
  T_world_last_good_ = kf_->T_world_kf;
  return kf_->T_world_kf;
}

void DirectOdometry::step_tracking(const ImagePyramid& pyramid, const SE3& T_prev_cur_guess, bool rotation_known,
                                   FrameResult& result) {
  const int levels = static_cast<int>(std::min(pyramid.levels.size(), kf_->pyramid.levels.size()));
  std::vector<std::vector<detail::LevelPoint>> points(static_cast<std::size_t>(levels));
  for (int l = 0; l < levels; ++l) {
    points[static_cast<std::size_t>(l)] = detail::level_points(*kf_, l, config_.depth, config_.tracking.min_points * 4);
  }
  const auto failure = [&](const detail::TrackResult& r) { return tracking_failure(r, config_.tracking); };
  const SE3 T_cur_kf_guess = (T_world_prev_ * T_prev_cur_guess).inverse() * kf_->T_world_kf;
  const std::optional<SO3> R_prior = rotation_known ? std::optional<SO3>(T_cur_kf_guess.rotation()) : std::nullopt;
  detail::TrackResult r = detail::track_frame(points, pyramid, T_cur_kf_guess, affine_, config_.tracking, R_prior);
  std::string why = failure(r);
  if (!why.empty()) {
    // The motion guess may be wrong (a sudden stop or turn): try again from no translation (and,
    // without a prior, no rotation) since the last frame.
    SE3 restart = T_cur_kf_;
    if (R_prior) restart.rotation() = *R_prior;
    detail::TrackResult again = detail::track_frame(points, pyramid, restart, affine_, config_.tracking, R_prior);
    const std::string why_again = failure(again);
    if (why_again.empty() || again.rms < r.rms) {
      r = again;
      why = why_again;
    }
  }
  result.tracked_points = r.points;
  result.residual = r.rms;
  if (!why.empty()) {
    result.state = TrackingState::kLost;
    result.message = why;
    state_ = State::empty;
    return;
  }
  T_cur_kf_ = r.T_cur_kf;
  affine_ = r.affine;
  // The depths measured in this frame keep the anchors' scale; the translation takes the correction.
  const detail::DepthUpdate depths = detail::update_depths(*kf_, pyramid.levels[0], T_cur_kf_, affine_, config_.depth);
  T_cur_kf_.translation() *= depths.scale;
  const SE3 T_world_cur = kf_->T_world_kf * T_cur_kf_.inverse();
  result.initialized = true;
  result.T_world_cam = T_world_cur;
  // exp(ξ) · T_cur_kf is T_world_cur · exp(−ξ): the same covariance in camera axes, its
  // translation lengthened with the frame's.
  const Eigen::Matrix<double, 6, 1> units =
      (Eigen::Matrix<double, 6, 1>() << Eigen::Vector3d::Constant(depths.scale), Eigen::Vector3d::Ones()).finished();
  result.covariance = units.asDiagonal() * r.covariance * units.asDiagonal();
  result.state = TrackingState::kTracking;
  T_world_last_good_ = T_world_cur;
  remember_pose(T_world_cur);
  if (need_keyframe(T_cur_kf_, affine_)) {
    result.T_world_cam = switch_keyframe(pyramid, T_world_cur);
    result.keyframe = true;
  }
}

FrameResult DirectOdometry::track(const CameraFrame& frame, const std::optional<SO3>& rotation_prior) {
  const double t0 = thread_cpu_seconds();
  FrameResult result;
  result.time = frame.time;
  result.T_world_cam = T_world_last_good_;
  const PinholeCamera& c = undistorter_.camera();
  ImagePyramid pyramid = build_pyramid(undistorter_.apply(frame), static_cast<float>(c.fx), static_cast<float>(c.fy),
                                       static_cast<float>(c.cx), static_cast<float>(c.cy), config_.pyramid_levels);
  // Constant motion, with the rotation replaced by the prior when there is one.
  SE3 T_prev_cur = T_world_prevprev_.inverse() * T_world_prev_;
  if (rotation_prior) {
    T_prev_cur.rotation() = *rotation_prior;
  }
  R_kf_cur_prior_ =
      R_kf_cur_prior_ && rotation_prior ? std::optional<SO3>(*R_kf_cur_prior_ * *rotation_prior) : std::nullopt;
  const double frame_contrast = contrast(pyramid.levels.back());
  if (frame_contrast < config_.tracking.min_contrast) {
    // A blank (black, saturated, covered) frame: nothing to track; start again afterwards.
    result.state = TrackingState::kLost;
    result.message = "blank frame (contrast " + std::to_string(frame_contrast) + ")";
    state_ = State::empty;
    result.seconds = thread_cpu_seconds() - t0;
    return result;
  }
  switch (state_) {
    case State::empty:
      begin_initialisation(std::move(pyramid), result);
      break;
    case State::initializing:
      step_initialisation(pyramid, T_prev_cur, result);
      break;
    case State::tracking:
      step_tracking(pyramid, T_prev_cur, rotation_prior.has_value(), result);
      if (state_ == State::empty) {
        // Lost: this frame may already start a new initialisation (it keeps the lost state).
        FrameResult restart;
        begin_initialisation(std::move(pyramid), restart);
      }
      break;
  }
  if (!result.tracking_ok()) {
    result.T_world_cam = T_world_last_good_;
  }
  result.seconds = thread_cpu_seconds() - t0;
  return result;
}

}  // namespace

std::unique_ptr<VisualOdometry> make_direct_odometry(const PinholeCamera& camera, const DirectConfig& config) {
  return std::make_unique<DirectOdometry>(camera, config);
}

}  // namespace fednav::vision
