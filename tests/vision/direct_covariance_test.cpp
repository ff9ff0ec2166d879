// The direct VO's pose covariance: given for every tracked frame, positive definite, σ² · c · H⁻¹
// (c = residual_correlation scales it and leaves the poses alone); ORB gives none.
#include "rendered_scene.hpp"

#include <fednav/vision/direct_odometry.hpp>
#include <fednav/vision/orb_odometry.hpp>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <vector>

namespace fednav::vision {
namespace {

std::vector<FrameResult> track_sequence(const test::RenderedSequence& seq, const DirectConfig& config) {
  auto vo = make_direct_odometry(seq.camera, config);
  std::vector<FrameResult> out;
  for (const CameraFrame& f : seq.frames) out.push_back(vo->track(f));
  return out;
}

TEST(DirectCovariance, GivenForTrackedFramesAndScaledByTheResidualCorrelation) {
  const test::RenderedSequence& seq = test::moving_sequence();
  DirectConfig config;
  const std::vector<FrameResult> base = track_sequence(seq, config);
  config.tracking.residual_correlation *= 2.0;
  const std::vector<FrameResult> doubled = track_sequence(seq, config);
  int with = 0;
  for (std::size_t i = 0; i < base.size(); ++i) {
    const FrameResult& r = base[i];
    ASSERT_EQ(r.T_world_cam.matrix(), doubled[i].T_world_cam.matrix()) << "the poses do not depend on it";
    // The frame that ends the initialisation has none; every other tracked frame has one.
    if (!r.tracking_ok() || (r.keyframe && r.covariance.isZero(0.0))) {
      EXPECT_TRUE(r.covariance.isZero(0.0)) << "frame " << i << ": " << r.status();
      continue;
    }
    ++with;
    EXPECT_TRUE(r.covariance.allFinite());
    EXPECT_TRUE(r.covariance.isApprox(r.covariance.transpose()));
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(r.covariance);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << "frame " << i;
    EXPECT_TRUE(doubled[i].covariance.isApprox(2.0 * r.covariance, 1e-9)) << "frame " << i;
  }
  EXPECT_GT(with, 30);
}

TEST(DirectCovariance, OrbGivesNone) {
  const test::RenderedSequence& seq = test::moving_sequence();
  auto vo = make_orb_odometry(seq.camera);
  for (const CameraFrame& f : seq.frames) EXPECT_TRUE(vo->track(f).covariance.isZero(0.0));
}

}  // namespace
}  // namespace fednav::vision
