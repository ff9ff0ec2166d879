#include <fednav/core/error.hpp>
#include <fednav/lidar/deskew.hpp>
#include <fednav/lidar/odometry.hpp>

#include "lidar/synthetic_lidar.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <functional>
#include <iostream>

namespace fednav::lidar {
namespace {

using test::Scene;

// The LiDAR sits 0.45 m above the body origin, turned 90° about z (the mounting is not trivial).
SE3 mounting() { return SE3(SO3::rot_z(M_PI / 2), Eigen::Vector3d(0.1, 0.0, 0.45)); }

struct Sequence {
  std::vector<LidarScan> scans;
  std::function<SE3(double)> path;  // the true T_world_body(t)
  [[nodiscard]] SE3 at(double t) const { return path(t); }
};

Sequence simulate(const Scene& scene, const std::function<SE3(double)>& T_world_body, int count,
                  const test::SweepConfig& sweep = {}) {
  Sequence s;
  s.path = T_world_body;
  const SE3 T_bl = mounting();
  for (int i = 0; i < count; ++i) {
    const double t0 = i * sweep.period;
    s.scans.push_back(test::sweep(
        scene, t0, [&](double t) { return T_world_body(t) * T_bl; }, sweep, i + 1));
  }
  return s;
}

// Starts from rest (the first scan, which founds the map, cannot be de-skewed): the time warp
// t²/2 over the first second, then t − 1/2.
double ease(double t) { return t < 1.0 ? 0.5 * t * t : t - 0.5; }

// A curved path through the office room at walking speed, turning.
SE3 office_path(double t) {
  t = ease(t);
  return SE3(SO3::rot_z(0.3 * t + 0.1 * std::sin(t)),
             Eigen::Vector3d(3.0 + 0.6 * t, 6.0 + 0.8 * std::sin(0.5 * t), 0.1));
}

TEST(Odometry, RecoversKnownMotionWithSmallDrift) {
  test::SweepConfig sweep;
  sweep.noise = 0.02;
  const Sequence seq = simulate(test::office_room(), office_path, 50, sweep);  // 5 s, 3 m, 1.5 rad
  Odometry odometry({}, mounting(), seq.at(0.0));
  double worst = 0.0;
  for (std::size_t i = 0; i < seq.scans.size(); ++i) {
    const OdometryResult r = odometry.process(seq.scans[i]);
    ASSERT_TRUE(r.valid) << i << ": " << r.status;
    EXPECT_FALSE(r.degenerate) << i << ": " << r.status;
    // The pose refers to the middle of the sweep.
    EXPECT_NEAR(r.time, seq.scans[i].time + 0.05, 1e-3);
    EXPECT_DOUBLE_EQ(r.time, odometry.reference_time(seq.scans[i]));
    const SE3 truth = seq.at(r.time);
    worst = std::max(worst, (r.T_world_body.translation() - truth.translation()).norm());
    EXPECT_LT((r.T_world_body.rotation().inverse() * truth.rotation()).angle(), 0.01) << i;
    // Covariance: symmetric positive definite.
    EXPECT_TRUE(r.covariance.isApprox(r.covariance.transpose()));
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6d>(r.covariance).eigenvalues().minCoeff(), 0.0);
    if (i > 2) {
      const Eigen::Vector3d v_true = (truth.translation() - seq.at(r.time - 0.1).translation()) / 0.1;
      EXPECT_LT((r.velocity_world - v_true).norm(), 0.1) << i;
    }
  }
  EXPECT_LT(worst, 0.05);  // 5 cm over 3 m of path and 86° of turn
}

double mean_error(const Sequence& seq, const OdometryConfig& config) {
  Odometry odometry(config, mounting(), seq.at(0.0));
  double sum = 0.0;
  for (std::size_t i = 0; i < seq.scans.size(); ++i) {
    const OdometryResult r = odometry.process(seq.scans[i]);
    sum += (r.T_world_body.translation() - seq.at(r.time).translation()).norm();
  }
  return sum / static_cast<double>(seq.scans.size());
}

TEST(Odometry, DeskewingReducesTheErrorOfDistortedScans) {
  // Fast turning (1.5 rad/s) and 1.5 m/s: a sweep is smeared by 8.6° and 15 cm.
  const auto fast = [](double t) {
    t = 3.0 * ease(t / 3.0);  // from rest to full speed in 0.3 s
    return SE3(SO3::rot_z(1.5 * t), Eigen::Vector3d(3.0 + 1.5 * t, 6.0 + 0.2 * t, 0.1));
  };
  const Sequence seq = simulate(test::office_room(), fast, 30, {});
  OdometryConfig on, off;
  off.deskew = false;
  const double error_on = mean_error(seq, on);
  const double error_off = mean_error(seq, off);
  EXPECT_LT(error_on, 0.03);
  EXPECT_LT(error_on, 0.5 * error_off) << "on " << error_on << " off " << error_off;
}

TEST(Odometry, DeskewUndoesAConstantTwist) {
  // A point fixed in the world, seen at two times of one sweep, lands at one body-frame position.
  const SE3 T_bl = mounting();
  Vector6d twist;
  twist << 1.0, 0.2, 0.0, 0.0, 0.0, 1.2;
  const Eigen::Vector3d p_body0(4.0, -2.0, 1.0);  // where the point is in the body frame at τ = 0
  std::vector<Eigen::Vector3d> measured;
  std::vector<double> times = {0.0, 0.03, 0.09};
  for (double tau : times) measured.push_back((SE3::exp(tau * twist) * T_bl).inverse() * p_body0);
  for (const auto& p : deskew(measured, times, T_bl, twist)) EXPECT_LT((p - p_body0).norm(), 1e-9);
  const SE3 a(SO3::rot_z(0.3), Eigen::Vector3d(1, 2, 3));
  EXPECT_LT((body_twist(a, a * SE3::exp(0.1 * twist), 0.1) - twist).norm(), 1e-9);
}

TEST(Odometry, FlagsTheFeaturelessCorridorAndKeepsThePredictionAlongIt) {
  const auto walk = [](double t) { return SE3(SO3(), Eigen::Vector3d(0.8 * ease(t), 0.0, 0.1)); };
  const Sequence seq = simulate(test::corridor(), walk, 30);
  Odometry odometry({}, mounting(), seq.at(0.0));
  int degenerate = 0;
  for (std::size_t i = 0; i < seq.scans.size(); ++i) {
    // The prediction: truth plus 5 cm along the corridor (an INS would give such a guess).
    const SE3 truth = seq.at(odometry.reference_time(seq.scans[i]));
    const SE3 predicted(truth.rotation(), truth.translation() + Eigen::Vector3d(0.05, 0, 0));
    const OdometryResult r = odometry.process(seq.scans[i], predicted);
    ASSERT_TRUE(r.valid) << r.status;
    if (i == 0) continue;
    degenerate += r.degenerate ? 1 : 0;
    EXPECT_GT(std::abs(r.degeneracy_detail.weakest_translation.x()), 0.99);
    EXPECT_LT(r.degeneracy, 0.03);
    // Along the corridor the prediction stands; across it the registration corrects.
    EXPECT_NEAR(r.T_world_body.translation().x() - truth.translation().x(), 0.05, 0.02) << i;
    EXPECT_NEAR(r.T_world_body.translation().y(), 0.0, 0.02) << i;
    // The covariance knows: far larger along the corridor than across.
    EXPECT_GT(r.covariance(0, 0), 100.0 * r.covariance(1, 1)) << i;
  }
  EXPECT_EQ(degenerate, static_cast<int>(seq.scans.size()) - 1);
}

TEST(Odometry, TheRoomIsNotDegenerate) {
  const Sequence seq = simulate(test::office_room(), office_path, 5);
  Odometry odometry({}, mounting(), seq.at(0.0));
  for (const LidarScan& scan : seq.scans) {
    const OdometryResult r = odometry.process(scan);
    EXPECT_FALSE(r.degenerate) << r.status;
  }
}

TEST(Odometry, EmptyScansAreRejectedAndPredictionGoesOn) {
  const Sequence seq = simulate(test::office_room(), office_path, 12);
  Odometry odometry({}, mounting(), seq.at(0.0));
  for (std::size_t i = 0; i < seq.scans.size(); ++i) {
    LidarScan scan = seq.scans[i];
    if (i == 6 || i == 7) scan.points.clear();
    if (i == 8) scan.points.resize(20);  // too few
    const OdometryResult r = odometry.process(scan);
    if (i >= 6 && i <= 8) {
      EXPECT_FALSE(r.valid);
      EXPECT_EQ(r.outcome, OdometryOutcome::kTooFewPoints) << r.status;
      // Constant velocity carries the pose on: within a few cm of the truth after 0.3 s.
      EXPECT_LT((r.T_world_body.translation() - seq.at(r.time).translation()).norm(), 0.05);
      EXPECT_GT(r.velocity_world.norm(), 0.1);
    } else {
      EXPECT_TRUE(r.valid) << i << ": " << r.status;
      EXPECT_LT((r.T_world_body.translation() - seq.at(r.time).translation()).norm(), 0.05) << i;
    }
  }
  // A scan from the past is refused without harm.
  const OdometryResult back = odometry.process(seq.scans[3]);
  EXPECT_FALSE(back.valid);
  EXPECT_EQ(back.outcome, OdometryOutcome::kNotAfterPrevious) << back.status;
}

TEST(Odometry, FirstScanEmptyThenTheMapStartsAtTheNextOne) {
  const Sequence seq = simulate(test::office_room(), office_path, 4);
  Odometry odometry({}, mounting(), seq.at(0.0));
  LidarScan empty;
  empty.time = -0.1;
  EXPECT_FALSE(odometry.process(empty).valid);
  for (std::size_t i = 0; i < seq.scans.size(); ++i) {
    const OdometryResult r = odometry.process(seq.scans[i], seq.at(odometry.reference_time(seq.scans[i])));
    EXPECT_TRUE(r.valid) << r.status;
    EXPECT_LT((r.T_world_body.translation() - seq.at(r.time).translation()).norm(), 0.05);
  }
}

TEST(Odometry, TheMapStaysBoundedOnALongPath) {
  // 45 m down a corridor with pillars every 4 m, map cropped at 15 m; the prediction is the truth
  // (this is about the map, not the tracking).
  Scene scene = test::corridor();
  for (int k = -10; k < 20; ++k) {
    scene.pillars.emplace_back(Eigen::Vector3d(4.0 * k, 0.9, 0), Eigen::Vector3d(4.0 * k + 0.3, 1.2, 3));
  }
  OdometryConfig config;
  config.map.max_distance = 15.0;
  const auto walk = [](double t) { return SE3(SO3(), Eigen::Vector3d(1.5 * ease(t), 0.0, 0.1)); };
  const Sequence seq = simulate(scene, walk, 300);
  Odometry odometry(config, mounting(), seq.at(0.0));
  std::size_t peak = 0;
  Eigen::Vector3d last = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < seq.scans.size(); ++i) {
    const OdometryResult r = odometry.process(seq.scans[i], seq.at(odometry.reference_time(seq.scans[i])));
    ASSERT_TRUE(r.valid) << i << r.status;
    peak = std::max(peak, r.map_points);
    last = r.T_world_body.translation();
  }
  const Eigen::Vector3d here = seq.at(odometry.reference_time(seq.scans.back())).translation();
  // 0.25 % of the path. Fed every scan, the map would hold each floor ring several times a few cm
  // apart from the start at rest; the planes fitted across those copies take their slope from the
  // pose errors, the next scans extrapolate it, and the pitch runs 0.03 rad off in the first metre:
  // 0.59 m of height error here. With map updates every 0.2 m
  // (OdometryConfig::map_update_distance) it is 0.05 m (0.003–0.05 m at 1–2 m/s, with or without
  // the pillars).
  EXPECT_LT((last - here).norm(), 0.0025 * 45.0);
  for (const auto& p : odometry.map_points()) EXPECT_LT((p - last).norm(), 15.0 + 2.0);
  // The crop keeps the voxels whose first point is within max_distance of the robot: 2 x 15 m of
  // corridor, 61 slices of 0.5 m voxels. In one slice the floor (z = 0) and the ceiling (z = 3) lie
  // on voxel boundaries, so each fills two layers of the 6 voxels across the 2.4 m, and each wall
  // the 4 voxels between them: 2·2·6 + 2·4 = 32 voxels; a pillar's front face (one slice in 8) adds
  // 6 more. At most max_points_per_voxel points each. (The perimeter of 10.8 m alone needs 22
  // voxels: 12 per slice would be too few.)
  const double v = config.map.voxel_size;
  const auto slices = static_cast<std::size_t>(std::ceil(2.0 * config.map.max_distance / v)) + 1;
  const std::size_t pillar_slices = static_cast<std::size_t>(std::ceil(2.0 * config.map.max_distance / 4.0));
  EXPECT_LT(peak, (slices * 32 + pillar_slices * 6) * static_cast<std::size_t>(config.map.max_points_per_voxel));
}

TEST(Odometry, RejectsBadConfiguration) {
  OdometryConfig c;
  c.max_range = 0.1;
  EXPECT_THROW(Odometry{c}, Error);
  c = {};
  c.registration_voxel_size = 0.0;
  EXPECT_THROW(Odometry{c}, Error);
  c = {};
  c.map_update_distance = -0.1;
  EXPECT_THROW(Odometry{c}, Error);
}

OdometryConfig paper_mode() {
  OdometryConfig c;
  c.mode = OdometryMode::kPaper;
  return c;
}

// The body-frame points of a scan taken standing still at T_world_body.
std::vector<Eigen::Vector3d> still_scan(const Scene& scene, const SE3& T_world_body, unsigned seed) {
  test::SweepConfig sweep;
  sweep.noise = 0.02;
  const LidarScan scan = test::sweep(
      scene, 0.0, [&](double) { return T_world_body * mounting(); }, sweep, seed);
  std::vector<Eigen::Vector3d> body;
  for (const LidarPoint& p : scan.points) body.push_back(mounting() * Eigen::Vector3d(p.x, p.y, p.z));
  return body;
}

TEST(PaperOdometry, TheFig2PipelineFindsAKnownMotionFromAnOffPrediction) {
  ScanToScan keyframes({}, {});
  const SE3 A(SO3::rot_z(0.4), Eigen::Vector3d(6.0, 5.0, 0.1));
  const SE3 B = A * SE3(SO3::rot_z(0.1), Eigen::Vector3d(0.4, 0.1, 0.0));
  ASSERT_TRUE(keyframes.offer_keyframe(keyframes.downsample(still_scan(test::office_room(), A, 1)), A));
  const std::vector<Eigen::Vector3d> scan = keyframes.downsample(still_scan(test::office_room(), B, 2));
  // 14 cm and 2° off, within max_correction. Measured: 1.0 cm and 0.0025 rad from the truth (the
  // scan-to-map registration of such a pair: about 1 mm).
  const SE3 predicted = SE3(SO3::rot_z(0.035), Eigen::Vector3d(0.1, -0.1, 0.0)) * B;
  const ScanToScanResult r = keyframes.register_scan(scan, predicted, 0.0);
  ASSERT_EQ(r.stage, ScanToScanStage::kKeypoints) << r.registration.failure;
  EXPECT_LT((r.registration.T_world_body.translation() - B.translation()).norm(), 0.02);
  EXPECT_LT((r.registration.T_world_body.rotation().inverse() * B.rotation()).angle(), 0.005);
  EXPECT_TRUE(r.registration.degeneracy_reason.empty()) << r.registration.degeneracy_reason;
  EXPECT_GT(r.registration.residual_variance, 0.0);
  // 0.41 m and 0.1 rad from the keyframe: not a keyframe yet (1 m, 0.2 rad); 1.2 m on, it is.
  EXPECT_FALSE(keyframes.offer_keyframe(scan, B));
  EXPECT_TRUE(keyframes.offer_keyframe(scan, A * SE3(SO3(), Eigen::Vector3d(1.2, 0.0, 0.0))));
}

TEST(PaperOdometry, ChainsTheMotionThroughTheRoom) {
  test::SweepConfig sweep;
  sweep.noise = 0.02;
  const Sequence seq = simulate(test::office_room(), office_path, 50, sweep);  // 5 s, 3 m, 1.5 rad
  for (const double keyframe_distance : {0.0, 1.0}) {
    OdometryConfig config = paper_mode();
    config.scan_to_scan.keyframe_distance = keyframe_distance;
    config.scan_to_scan.keyframe_angle = keyframe_distance > 0.0 ? 0.2 : 0.0;
    Odometry odometry(config, mounting(), seq.at(0.0));
    double worst = 0.0, worst_angle = 0.0;
    for (std::size_t i = 0; i < seq.scans.size(); ++i) {
      const OdometryResult r = odometry.process(seq.scans[i]);
      ASSERT_TRUE(r.valid) << i << ": " << r.status;
      EXPECT_FALSE(r.degenerate) << i << ": " << r.status;
      const SE3 truth = seq.at(r.time);
      worst = std::max(worst, (r.T_world_body.translation() - truth.translation()).norm());
      worst_angle = std::max(worst_angle, (r.T_world_body.rotation().inverse() * truth.rotation()).angle());
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix6d>(r.covariance).eigenvalues().minCoeff(), 0.0);
      EXPECT_TRUE(odometry.map_points().empty());
    }
    std::cout << "keyframes " << keyframe_distance << " m apart: worst " << worst << " m, " << worst_angle << " rad\n";
    // Measured: scan after scan 0.12 m and 0.019 rad, keyframes 1 m apart 0.068 m and 0.019 rad
    // (the scan-to-map odometry: < 0.05 m and 0.01 rad, RecoversKnownMotionWithSmallDrift).
    EXPECT_LT(worst, keyframe_distance > 0.0 ? 0.1 : 0.2) << "keyframes " << keyframe_distance << " m apart";
    EXPECT_LT(worst_angle, 0.03) << "keyframes " << keyframe_distance << " m apart";
  }
}

TEST(PaperOdometry, ReportsInWorldAxesWhereverTheWorldFrameIs) {
  // The same two scans with the world frame moved far and turned: the pose moves with it, and the
  // information of [position; rotation] about the body turns with it and does not change otherwise.
  const SE3 A(SO3::rot_z(0.4), Eigen::Vector3d(6.0, 5.0, 0.1));
  const SE3 B = A * SE3(SO3::rot_z(0.1), Eigen::Vector3d(0.4, 0.1, 0.0));
  const SE3 W(SO3::rot_z(1.0) * SO3::rot_x(0.2), Eigen::Vector3d(100.0, -50.0, 3.0));
  auto registered = [&](const SE3& T_world) {
    ScanToScan keyframes({}, {});
    (void)keyframes.offer_keyframe(keyframes.downsample(still_scan(test::office_room(), A, 1)), T_world * A);
    const std::vector<Eigen::Vector3d> scan = keyframes.downsample(still_scan(test::office_room(), B, 2));
    return keyframes.register_scan(scan, T_world * B, 0.0).registration;
  };
  const ScanToMapResult here = registered(SE3());
  const ScanToMapResult there = registered(W);
  ASSERT_TRUE(here.ok && there.ok) << here.failure << there.failure;
  EXPECT_LT(((W * here.T_world_body).inverse() * there.T_world_body).log().norm(), 1e-6);
  Matrix6d D = Matrix6d::Zero();
  D.topLeftCorner<3, 3>() = D.bottomRightCorner<3, 3>() = W.rotation().matrix();
  EXPECT_LT((there.information - D * here.information * D.transpose()).norm(), 1e-6 * here.information.norm());
  EXPECT_GT(here.information.norm(), 0.0);
}

TEST(PaperOdometry, RejectsBadConfiguration) {
  OdometryConfig c = paper_mode();
  c.scan_to_scan.keyframe_distance = -1.0;
  EXPECT_THROW(Odometry{c}, Error);
  c = paper_mode();
  c.scan_to_scan.max_correction = 0.0;
  EXPECT_THROW(Odometry{c}, Error);
}

TEST(ScanToMap, RejectsANegativeNoiseFloor) {
  ScanToMapConfig c;
  c.noise_floor_step = -1.0;
  const VoxelMap map;
  EXPECT_THROW((void)register_scan({Eigen::Vector3d::Zero()}, map, SE3(), 1.0, c), Error);
}

}  // namespace
}  // namespace fednav::lidar
