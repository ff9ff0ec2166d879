// The direct odometry keeps its metric scale over a longer rendered sequence: the camera goes back
// and forth in the room for 15 s (some 20 keyframes, each taking its depths from the last), and the
// ratio of estimated to true path length late in the sequence matches the one early on. Before the
// depth filter had a scale anchor the map shrank with every keyframe (late/early ≈ 0.5 here, and
// to a few per cent within 20 s on the simulated office circle).
// The gyro rotation prior is a constraint on the tracked rotation (last test).
#include "rendered_scene.hpp"

#include <fednav/vision/direct_odometry.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

namespace fednav::vision {
namespace {

// Back and forth along the room's x axis (±1 m, a period of 10 s) looking along +x, with a sideways
// sway, a slow bob and a gentle yaw: the wall comes closer and recedes again, so the depths of
// every keyframe differ from the first one's.
SE3 back_and_forth(Time t) {
  const double w = 2.0 * std::numbers::pi / 10.0;
  return test::looking_along_x(
      {2.5 + 1.0 * std::sin(w * t), 2.0 + 0.2 * std::sin(1.3 * t), 1.2 + 0.1 * std::sin(0.7 * t)},
      0.1 * std::sin(0.5 * t));
}

// Estimated over true path length over frames [from, to), consecutive tracked frames only.
double path_ratio(const std::vector<FrameResult>& results, const std::vector<SE3>& truth, int from, int to) {
  double est = 0, ref = 0;
  for (int i = from + 1; i < to; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (results[k].tracking_ok() && results[k - 1].tracking_ok()) {
      est += (results[k].T_world_cam.translation() - results[k - 1].T_world_cam.translation()).norm();
      ref += (truth[k].translation() - truth[k - 1].translation()).norm();
    }
  }
  return ref > 0 ? est / ref : 0.0;
}

TEST(DirectScale, PathLengthRatioStaysOverFifteenSeconds) {
  constexpr int kFrames = 15 * 30;
  const test::RenderedSequence seq = test::render_sequence(kFrames, back_and_forth);
  auto vo = make_direct_odometry(seq.camera);
  std::vector<FrameResult> results;
  int tracked = 0, keyframes = 0;
  for (const CameraFrame& f : seq.frames) {
    results.push_back(vo->track(f));
    tracked += results.back().tracking_ok() ? 1 : 0;
    keyframes += results.back().keyframe ? 1 : 0;
  }
  ASSERT_GT(tracked, kFrames * 9 / 10) << "tracking lost too often for the scale to mean anything";
  ASSERT_GE(keyframes, 10) << "too few keyframes to test the depth hand-over";
  // Two 4-s windows of the same shape (each holds one turn of the motion): 1–5 s and 11–15 s.
  const double early = path_ratio(results, seq.T_world_cam, 30, 150);
  const double late = path_ratio(results, seq.T_world_cam, 330, 450);
  ASSERT_GT(early, 0.0);
  EXPECT_NEAR(late / early, 1.0, 0.25) << "scale early " << early << " map units per m, late " << late;
}

// A ground robot driving a circle (radius 1 m at 0.3 m/s, 17°/s of yaw) with its camera looking
// ahead, as on the simulated office circle: most of the flow is yaw, and a small yaw error looks
// like a sideways step.
SE3 circling(Time t) {
  const double w = 0.3, a = w * t;
  return test::looking_along_x({3.0 + std::sin(a), 2.0 - std::cos(a), 1.2}, a);
}

struct CircleRun {
  double rotation_error = 0.0;  // rad, mean over consecutive tracked frames of the relative rotation error
};

// The direct VO on the circle, with or without the true camera rotation since the previous frame as
// its prior (what the gyro gives the pipeline), optionally off by `prior_yaw_bias` rad per frame.
CircleRun run_circle(bool rotation_prior, double prior_yaw_bias = 0.0) {
  constexpr int kFrames = 8 * 30;
  static const test::RenderedSequence seq = test::render_sequence(kFrames, circling);
  auto vo = make_direct_odometry(seq.camera);
  std::vector<FrameResult> results;
  for (std::size_t i = 0; i < seq.frames.size(); ++i) {
    std::optional<SO3> prior;
    if (rotation_prior && i > 0) {
      prior = (seq.T_world_cam[i - 1].inverse() * seq.T_world_cam[i]).rotation() * SO3::exp({0.0, prior_yaw_bias, 0.0});
    }
    results.push_back(vo->track(seq.frames[i], prior));
  }
  CircleRun run;
  int tracked = 0, pairs = 0;
  for (std::size_t i = 1; i < results.size(); ++i) {
    if (!results[i].tracking_ok() || !results[i - 1].tracking_ok()) continue;
    ++tracked;
    const SO3 est = (results[i - 1].T_world_cam.inverse() * results[i].T_world_cam).rotation();
    const SO3 truth = (seq.T_world_cam[i - 1].inverse() * seq.T_world_cam[i]).rotation();
    run.rotation_error += (est.inverse() * truth).angle();
    ++pairs;
  }
  EXPECT_GT(tracked, kFrames * 3 / 4);
  run.rotation_error /= std::max(pairs, 1);
  return run;
}

// The prior is a constraint, not only a start: with the true rotation the frame-to-frame rotation
// error falls from ~9e-4 to ~3e-5 rad, and a prior that is off by 2e-4 rad per frame is followed.
// (The scale itself is kept on the office circle — bench_vo --gyro, docs/vision.md —; this room's
// near walls do not make the photometric error trade yaw for a sideways step enough to show it.)
TEST(DirectScale, GyroRotationPriorHoldsTheRotationToIt) {
  constexpr double kBias = 2e-4;
  const CircleRun without = run_circle(false);
  const CircleRun with_prior = run_circle(true);
  const CircleRun biased = run_circle(true, kBias);
  EXPECT_LT(with_prior.rotation_error, 0.1 * without.rotation_error)
      << "with " << with_prior.rotation_error << " rad, without " << without.rotation_error << " rad per frame";
  EXPECT_NEAR(biased.rotation_error, kBias, 0.3 * kBias);
}

}  // namespace
}  // namespace fednav::vision
