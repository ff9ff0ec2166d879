// Both odometries on rendered sequences with known motion: the Sim(3)-aligned trajectory is close,
// a static camera gives no motion, black frames are "lost" (not a crash) and tracking comes back.
#include "rendered_scene.hpp"
#include "support/test_data.hpp"

#include <fednav/eval/alignment.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/vision/direct_odometry.hpp>
#include <fednav/vision/orb_odometry.hpp>

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace fednav::vision {
namespace {

using test::moving_sequence;

std::unique_ptr<VisualOdometry> make(const std::string& method, const PinholeCamera& camera) {
  return method == "orb" ? make_orb_odometry(camera) : make_direct_odometry(camera);
}

struct Score {
  int tracked = 0;
  int first_tracked = -1;
  double ate = 0.0;   // m, after Sim(3) alignment
  double path = 0.0;  // m, ground-truth path length over the tracked frames
};

Score score(const std::vector<FrameResult>& results, const std::vector<SE3>& truth) {
  Score s;
  std::vector<Eigen::Vector3d> est, ref;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!results[i].tracking_ok()) {
      continue;
    }
    if (s.first_tracked < 0) {
      s.first_tracked = static_cast<int>(i);
    }
    ++s.tracked;
    est.push_back(results[i].T_world_cam.translation());
    ref.push_back(truth[i].translation());
  }
  if (est.size() < 3) {
    return s;
  }
  const eval::AlignmentResult a = eval::umeyama(est, ref, true);
  double sq = 0;
  for (std::size_t k = 0; k < est.size(); ++k) {
    sq += (a.scale * (a.T_ref_est.linear() * est[k]) + a.T_ref_est.translation() - ref[k]).squaredNorm();
    if (k > 0) {
      s.path += (ref[k] - ref[k - 1]).norm();
    }
  }
  s.ate = std::sqrt(sq / static_cast<double>(est.size()));
  return s;
}

class Odometry : public ::testing::TestWithParam<std::string> {};

TEST_P(Odometry, FollowsARenderedSequenceUpToScale) {
  const auto& seq = moving_sequence();
  auto vo = make(GetParam(), seq.camera);
  std::vector<FrameResult> results;
  for (const CameraFrame& f : seq.frames) {
    results.push_back(vo->track(f));
    EXPECT_TRUE(results.back().T_world_cam.translation().allFinite());
  }
  const Score s = score(results, seq.T_world_cam);
  ASSERT_GE(s.first_tracked, 0) << GetParam() << " never initialised";
  EXPECT_LT(s.first_tracked, 45) << "initialisation too late";
  // Once initialised, every frame is tracked.
  EXPECT_EQ(s.tracked, static_cast<int>(results.size()) - s.first_tracked);
  EXPECT_GT(s.path, 0.3);
  EXPECT_LT(s.ate, 0.05 * s.path) << GetParam() << ": ATE " << s.ate << " m over " << s.path << " m";
}

TEST_P(Odometry, StaticCameraEstimatesNoMotion) {
  const test::RenderedSequence seq = test::render_sequence(25, [](Time) {
    return test::looking_along_x({1.0, 2.0, 1.2}, 0.1);
  });
  auto vo = make(GetParam(), seq.camera);
  for (const CameraFrame& f : seq.frames) {
    const FrameResult r = vo->track(f);
    // No parallax: the map never starts, or if it does the camera stays where it was.
    EXPECT_LT(r.T_world_cam.translation().norm(), 1e-2) << r.status();
    EXPECT_LT(r.T_world_cam.rotation().angle(), 1e-2) << r.status();
  }
}

TEST_P(Odometry, BlackFramesAreLostThenTrackingReturns) {
  const auto& seq = moving_sequence();
  auto vo = make(GetParam(), seq.camera);
  bool lost_seen = false;
  int tracked_after = 0;
  for (std::size_t i = 0; i < seq.frames.size(); ++i) {
    CameraFrame f = seq.frames[i];
    const bool black = i >= 50 && i < 55;
    if (black) {
      std::fill(f.pixels.begin(), f.pixels.end(), std::uint8_t{0});
    }
    const FrameResult r = vo->track(f);
    if (black) {
      EXPECT_FALSE(r.tracking_ok()) << "frame " << i;
      lost_seen = lost_seen || r.state == TrackingState::kLost;
    }
    if (i >= 55 && r.tracking_ok()) {
      ++tracked_after;
    }
  }
  EXPECT_TRUE(lost_seen);
  EXPECT_GT(tracked_after, 5) << GetParam() << " did not recover";
}

INSTANTIATE_TEST_SUITE_P(Vision, Odometry, ::testing::Values("direct", "orb"));

TEST(OdometryReal, EurocStaticCameraStaysPut) {
  FEDNAV_REQUIRE_SHARED_DATA("vision/euroc_V1_01_easy_micro/cam0/data.csv");
  const io::Dataset ds = io::Dataset::open(fednav::test::shared_data("vision/euroc_V1_01_easy_micro"));
  ASSERT_TRUE(ds.sensors().camera.has_value());
  const io::CameraInfo& c = *ds.sensors().camera;
  const PinholeCamera camera{c.width, c.height, c.fx, c.fy, c.cx, c.cy, c.distortion};
  ASSERT_GE(ds.camera_index().size(), 5u);
  for (const std::string method : {"direct", "orb"}) {
    auto vo = make(method, camera);
    for (std::size_t i = 0; i < ds.camera_index().size(); ++i) {
      const FrameResult r = vo->track(ds.load_camera_frame(i));
      EXPECT_LT(r.T_world_cam.translation().norm(), 2e-2) << method << " frame " << i << ": " << r.status();
    }
  }
}

}  // namespace
}  // namespace fednav::vision
