// The direct odometry keeps its metric scale over a longer rendered sequence: the camera goes back
// and forth in the room for 15 s (some 20 keyframes, each taking its depths from the last), and the
// ratio of estimated to true path length late in the sequence matches the one early on. Before the
// depth filter had a scale anchor the map shrank with every keyframe (late/early ≈ 0.5 here, and
// to a few per cent within 20 s on the simulated office circle).
#include "rendered_scene.hpp"

#include <fednav/vision/direct_odometry.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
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
    if (results[k].tracking_ok && results[k - 1].tracking_ok) {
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
    tracked += results.back().tracking_ok ? 1 : 0;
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

}  // namespace
}  // namespace fednav::vision
