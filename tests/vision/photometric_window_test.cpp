// The direct odometry's window optimisation (src/vision/photometric_window.hpp) on keyframes of a
// rendered sequence with known motion and ray-cast true depths: from perturbed poses and depths it
// converges to the truth, and marginalising a keyframe keeps the minimum of the energy for the
// keyframes and points that stay.
#include "vision/photometric_window.hpp"
#include "rendered_scene.hpp"

#include <fednav/vision/camera.hpp>
#include <fednav/vision/point_selection.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace fednav::vision {
namespace {

using detail::Keyframe;
using detail::KeyframePoint;

// Frames of the moving sequence made keyframes (0.4 m/s: 8 frames ≈ 11 cm apart).
constexpr std::array<std::size_t, 4> kKeyframes{0, 8, 16, 24};

// A keyframe at its true pose with the selected points at their true (ray-cast) inverse depths,
// "mature" (high information) so that the window uses them.
std::shared_ptr<Keyframe> true_keyframe(const test::RenderedSequence& seq, std::size_t i) {
  const PinholeCamera& c = seq.camera;
  const Undistorter undistorter(c);
  auto kf = std::make_shared<Keyframe>();
  kf->pyramid = build_pyramid(undistorter.apply(seq.frames[i]), static_cast<float>(c.fx), static_cast<float>(c.fy),
                              static_cast<float>(c.cx), static_cast<float>(c.cy), 1);
  kf->T_world_kf = seq.T_world_cam[i];
  const PyramidLevel& L = kf->pyramid.levels[0];
  for (const Eigen::Vector2i& px : select_points(L, PointSelectionConfig{})) {
    KeyframePoint p;
    p.pixel = px.cast<float>();
    p.ray = Eigen::Vector3f((p.pixel.x() - L.cx) / L.fx, (p.pixel.y() - L.cy) / L.fy, 1.0f);
    const Eigen::Vector3d direction = kf->T_world_kf.rotation() * p.ray.cast<double>().normalized();
    const auto hit = test::room_caster().intersect(kf->T_world_kf.translation(), direction, 50.0);
    if (!hit) continue;
    p.idepth = static_cast<float>(p.ray.cast<double>().norm() / hit->distance);  // 1 / z
    p.info = 1e6f;
    detail::sample_reference(L, p.pixel, p.reference);
    kf->points.push_back(p);
  }
  return kf;
}

// Inverse depths of a keyframe's points by pixel (the window drops points no keyframe sees).
using DepthMap = std::map<std::pair<int, int>, float>;

DepthMap depth_map(const Keyframe& kf) {
  DepthMap m;
  for (const KeyframePoint& p : kf.points) {
    m[{static_cast<int>(p.pixel.x()), static_cast<int>(p.pixel.y())}] = p.idepth;
  }
  return m;
}

struct TrueWindow {
  std::vector<std::shared_ptr<Keyframe>> keyframes;
  std::vector<DepthMap> idepths;  // true, per keyframe
};

TrueWindow true_window() {
  const test::RenderedSequence& seq = test::moving_sequence();
  TrueWindow w;
  for (std::size_t i : kKeyframes) {
    w.keyframes.push_back(true_keyframe(seq, i));
    w.idepths.push_back(depth_map(*w.keyframes.back()));
  }
  return w;
}

double translation_error(const Keyframe& kf, const SE3& truth) {
  return (kf.T_world_kf.translation() - truth.translation()).norm();
}
double rotation_error(const Keyframe& kf, const SE3& truth) {
  return (kf.T_world_kf.rotation().inverse() * truth.rotation()).angle();
}

// Median relative inverse-depth error of the keyframe's points against `reference`.
double median_depth_error(const Keyframe& kf, const DepthMap& reference) {
  std::vector<double> e;
  for (const auto& [pixel, d] : depth_map(kf)) {
    const float ref = reference.at(pixel);
    e.push_back(std::abs(d - ref) / ref);
  }
  std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2), e.end());
  return e[e.size() / 2];
}

void perturb_depths(Keyframe& kf, double relative, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (KeyframePoint& p : kf.points) p.idepth *= 1.0f + static_cast<float>(relative) * u(rng);
}

void perturb_pose(Keyframe& kf, double metres, double radians, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector6d xi;
  xi << metres * u(rng), metres * u(rng), metres * u(rng), radians * u(rng), radians * u(rng), radians * u(rng);
  kf.T_world_kf = kf.T_world_kf * SE3::exp(xi);
}

DirectWindowConfig window_config() {
  DirectWindowConfig c;
  c.max_points = 100000;  // every point: the test is about the optimum, not speed
  return c;
}

// Poses perturbed by up to 2 cm and 0.6°, inverse depths by up to ±15 % (median error 7.5 %); the
// first keyframe holds the gauge. After the optimisation the poses are within 6 mm and 0.1° and the
// depths within 3.5 % (median) of the truth, without bias (the rendered images are noisy and
// smoothed by the camera's image processing, and the keyframes 8 cm apart with the walls 2–5 m
// away: not exactly).
TEST(PhotometricWindow, ConvergesToTheTruePosesAndDepths) {
  const test::RenderedSequence& seq = test::moving_sequence();
  TrueWindow w = true_window();
  std::mt19937 rng(3);
  detail::PhotometricWindow window(window_config(), DirectDepthConfig{});
  for (std::size_t k = 0; k < w.keyframes.size(); ++k) {
    Keyframe& kf = *w.keyframes[k];
    if (k > 0) perturb_pose(kf, 0.02, 0.01, rng);
    perturb_depths(kf, 0.15, rng);
    window.add(w.keyframes[k]);
  }
  const double depth_error_before = median_depth_error(*w.keyframes[1], w.idepths[1]);
  const detail::WindowResult r = window.optimise(30);
  EXPECT_LT(r.energy_after, 0.5 * r.energy_before);
  ASSERT_GT(r.points, 1000);
  for (std::size_t k = 1; k < w.keyframes.size(); ++k) {
    const SE3& truth = seq.T_world_cam[kKeyframes[k]];
    EXPECT_LT(translation_error(*w.keyframes[k], truth), 0.006) << "keyframe " << k;
    EXPECT_LT(rotation_error(*w.keyframes[k], truth), 0.1 * std::numbers::pi / 180) << "keyframe " << k;
  }
  // The newest keyframe's points are not in the optimisation (they are still being filtered).
  for (std::size_t k = 0; k + 1 < w.keyframes.size(); ++k) {
    EXPECT_LT(median_depth_error(*w.keyframes[k], w.idepths[k]), 0.035) << "keyframe " << k;
  }
  EXPECT_LT(median_depth_error(*w.keyframes[1], w.idepths[1]), 0.4 * depth_error_before);
}

struct State {
  std::vector<SE3> poses;
};

State state_of(const detail::PhotometricWindow& window) {
  State s;
  for (std::size_t k = 0; k < window.size(); ++k) s.poses.push_back(window.frame(k).T_world_kf);
  return s;
}

// Largest translation between the window's poses and `s`'s (from keyframe `first` of `s` on).
double max_pose_change(const detail::PhotometricWindow& window, const State& s, std::size_t first) {
  double m = 0;
  for (std::size_t k = 0; k < window.size(); ++k)
    m = std::max(m, translation_error(window.frame(k), s.poses[k + first]));
  return m;
}

// The full problem (without the residuals of the later keyframes' points in keyframe 0, which
// marginalisation drops as DSO does) is solved; keyframe 0 and its points are then marginalised.
// The optimum of the reduced problem with the prior is the full problem's: started there, the
// optimisation stays (0.5 µm), while without the prior (keyframe 0 and its points simply removed)
// it moves away (1.4 mm).
TEST(PhotometricWindow, MarginalisationKeepsTheMinimum) {
  TrueWindow w = true_window();
  detail::PhotometricWindow window(window_config(), DirectDepthConfig{});
  for (const auto& kf : w.keyframes) window.add(kf);
  window.drop_residuals_into(0);
  (void)window.optimise(30);
  const State optimum = state_of(window);

  // Without the prior: the same keyframes and points from the optimum, keyframe 1 holding the gauge.
  detail::PhotometricWindow without_prior(window_config(), DirectDepthConfig{});
  for (std::size_t k = 1; k < w.keyframes.size(); ++k) {
    without_prior.add(std::make_shared<Keyframe>(*w.keyframes[k]));
  }
  (void)without_prior.optimise(10);
  const double moved_without_prior = max_pose_change(without_prior, optimum, 1);

  window.marginalise(0);
  ASSERT_EQ(window.size(), w.keyframes.size() - 1);
  const double energy_at_optimum = window.energy();
  const detail::WindowResult stay = window.optimise(10);
  const double moved_with_prior = max_pose_change(window, optimum, 1);
  EXPECT_LT(moved_with_prior, 1e-5) << "m; without the prior " << moved_without_prior << " m";
  EXPECT_GT(moved_without_prior, 100.0 * moved_with_prior);
  EXPECT_GT(stay.energy_after, (1.0 - 1e-3) * energy_at_optimum) << "the optimum was not the minimum";
}

}  // namespace
}  // namespace fednav::vision
