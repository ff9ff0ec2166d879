// The INS and the alignment on real IMUs (../shared/data/imu, see its MANIFEST.md): EuRoC V1_01
// (ADIS16448, 200 Hz, Vicon truth) and BROAD (9-axis IMU, 285.7 Hz, optical motion-capture truth).
// Bounds are loose but would break on a wrong frame, sign or unit; the measured figures are in
// docs/ins.md (bench_ins prints them).

#include "support/test_data.hpp"

#include <fednav/core/error.hpp>
#include <fednav/core/euler.hpp>
#include <fednav/ins/alignment.hpp>
#include <fednav/ins/error_model.hpp>
#include <fednav/ins/orientation_error.hpp>
#include <fednav/ins/orientation_filter.hpp>
#include <fednav/ins/strapdown.hpp>
#include <fednav/io/broad_hdf5.hpp>
#include <fednav/io/groundtruth_csv.hpp>
#include <fednav/io/imu_csv.hpp>
#include <fednav/io/text_table.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fednav::ins {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const char* const kEurocImu = "imu/euroc_V1_01_easy/imu0_data.csv";
const char* const kEurocGt = "imu/euroc_V1_01_easy/groundtruth_V1_01_easy_vicon2gt_20hz.csv";

// The MAV sits on the floor with its rotors spinning: vibration, so the still thresholds are wider
// than for a robot at rest.
StillDetectorConfig euroc_still() {
  StillDetectorConfig c;
  c.accel_std_max = 0.6;
  c.gyro_std_max = 0.1;
  c.gravity = 9.81;
  return c;
}

const NavState& state_at(const std::vector<NavState>& gt, Time t) {
  std::size_t i = 0;
  while (i + 1 < gt.size() && gt[i].time < t) ++i;
  return gt[i];
}

TEST(RealImu, EurocLevellingAtTheStillStartMatchesViconAttitude) {
  FEDNAV_REQUIRE_SHARED_DATA(kEurocImu);
  FEDNAV_REQUIRE_SHARED_DATA(kEurocGt);
  const auto imu = io::read_imu_csv(test::shared_data(kEurocImu));
  const auto gt = io::read_groundtruth_csv(test::shared_data(kEurocGt));
  const auto still = detect_still_intervals(imu, euroc_still());
  ASSERT_FALSE(still.empty());
  const TimeInterval w = still.front();
  EXPECT_LT(w.begin - imu.front().time, 2.0);  // the recording starts still
  EXPECT_GT(w.duration(), 2.0);
  // The truth agrees that the body does not move in the window.
  EXPECT_LT((state_at(gt, w.end).T_world_body.translation() - state_at(gt, w.begin).T_world_body.translation()).norm(),
            0.02);

  const LevellingResult lv = level(imu, w);
  const SO3 R_true = state_at(gt, 0.5 * (w.begin + w.end)).T_world_body.rotation();
  const EulerZYX truth = to_euler_zyx(R_true);
  // Tilt: angle between the measured and the true "up" in body axes (well conditioned at any pitch).
  const Eigen::Vector3d up_true = R_true.inverse() * Eigen::Vector3d::UnitZ();
  const double tilt = std::acos(std::clamp(up_true.dot(lv.mean_specific_force.normalized()), -1.0, 1.0));
  EXPECT_LT(tilt, 1.0 * kDeg);  // measured 0.57°
  EXPECT_LT(std::abs(wrap_angle(lv.pitch - truth.pitch)), 1.0 * kDeg);
  // Roll is ill-conditioned at this mounting (pitch ≈ −68°): a wider bound.
  EXPECT_LT(std::abs(wrap_angle(lv.roll - truth.roll)), 2.0 * kDeg);

  // Gyro bias from the still window vs the bias vicon2gt estimated (columns 11–13).
  const auto rows = io::parse_numeric_table(io::read_text_file(test::shared_data(kEurocGt)), kEurocGt);
  const Eigen::Vector3d bias_gt(rows.front().values[11], rows.front().values[12], rows.front().values[13]);
  EXPECT_LT((lv.mean_angular_velocity - bias_gt).norm(), 2e-3);
  EXPECT_GT(bias_gt.norm(), 0.05);  // the bias is large, so this comparison means something
}

TEST(RealImu, EurocFreeInertialDriftOver10sIsWhatTheLevellingTiltPredicts) {
  FEDNAV_REQUIRE_SHARED_DATA(kEurocImu);
  FEDNAV_REQUIRE_SHARED_DATA(kEurocGt);
  const auto imu = io::read_imu_csv(test::shared_data(kEurocImu));
  const auto gt = io::read_groundtruth_csv(test::shared_data(kEurocGt));
  const TimeInterval w = detect_still_intervals(imu, euroc_still()).front();
  const LevellingResult lv = level(imu, w);
  const NavState& start = state_at(gt, w.end);
  InsState s;
  s.time = start.time;
  s.p_nav = start.T_world_body.translation();
  s.R_nav_body = from_euler_zyx({to_euler_zyx(start.T_world_body.rotation()).yaw, lv.pitch, lv.roll});
  s.gyro_bias = lv.mean_angular_velocity;
  StrapdownConfig config;
  config.frame.gravity_constant = 9.81;
  Strapdown ins(config, s);
  std::size_t k = 0;
  while (imu[k].time < s.time) ++k;
  ImuSample first = imu[k];
  first.time = s.time;
  ins.propagate(first);
  if (imu[k].time <= s.time) ++k;
  const NavState& end = state_at(gt, s.time + 10.0);
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(15, 15);
  for (; imu[k].time <= end.time; ++k) {
    const auto m =
        make_error_model(ErrorModelKind::k15, ins.state(), *ins.last_sample(), euroc_adis16448_noise(), config.frame);
    const auto d = discretize_van_loan(m, imu[k].time - ins.state().time);
    P = d.Phi * P * d.Phi.transpose() + d.Qd;
    ASSERT_TRUE(ins.propagate(imu[k]).ok());
  }
  const double error = (ins.state().p_nav - end.T_world_body.translation()).norm();
  const Eigen::Vector3d up_true = start.T_world_body.rotation().inverse() * Eigen::Vector3d::UnitZ();
  const double tilt = std::acos(std::clamp(up_true.dot(lv.mean_specific_force.normalized()), -1.0, 1.0));
  const double T = end.time - s.time;
  const double tilt_prediction = 0.5 * 9.81 * tilt * T * T;  // ½ g θ t²
  const double noise_sigma = std::sqrt(P.block<3, 3>(0, 0).trace());
  EXPECT_GT(error, 0.3);  // a MEMS INS does drift: metres in 10 s
  EXPECT_LT(error, tilt_prediction + 3.0 * noise_sigma);
  EXPECT_GT(noise_sigma, 0.1);
  EXPECT_LT(noise_sigma, 1.0);
}

const char* const kBroadSlowRotation = "imu/broad/02_undisturbed_slow_rotation_B.hdf5";
const char* const kBroadFastTranslation = "imu/broad/15_undisturbed_fast_translation_A.hdf5";

// Aligns on the still prefix of a BROAD trial (before the first scored sample) and runs the filter;
// returns the BROAD RMSE over the scored samples.
OrientationError run_broad(const io::BroadTrial& trial, const OrientationFilterConfig& config) {
  std::size_t first_move = 0;
  while (!trial.movement[first_move]) ++first_move;
  const TimeInterval still{0.0, trial.imu[first_move].time - 1.0};
  const SO3 R0 = attitude_from_accel_mag(trial.imu, trial.mag, still);
  OrientationFilter filter(config, R0, level(trial.imu, still).mean_angular_velocity);
  std::vector<OrientationError> errors;
  for (std::size_t k = 0; k < trial.imu.size(); ++k) {
    filter.update(trial.imu[k], &trial.mag[k]);
    if (trial.movement[k] && trial.opt_quat[k].coeffs().allFinite()) {
      errors.push_back(orientation_error(filter.R_nav_body(), SO3(trial.opt_quat[k])));
    }
  }
  EXPECT_GT(errors.size(), trial.imu.size() / 2);
  return rms(errors);
}

TEST(RealImu, BroadTrialReadsWithUnitQuaternionsAndAStillStart) {
  FEDNAV_REQUIRE_SHARED_DATA(kBroadSlowRotation);
  const auto trial = io::read_broad_hdf5(test::shared_data(kBroadSlowRotation));
  EXPECT_NEAR(trial.sampling_rate, 285.714, 1e-3);
  ASSERT_GT(trial.imu.size(), 10000u);
  EXPECT_EQ(trial.mag.size(), trial.imu.size());
  EXPECT_NEAR(trial.imu.front().specific_force.norm(), 9.81, 0.1);
  EXPECT_NEAR(trial.mag.front().field.norm(), 45.0, 10.0);  // µT, the Earth's field
  EXPECT_FALSE(trial.movement.front());
  std::size_t finite = 0;
  for (const auto& q : trial.opt_quat) {
    if (!q.coeffs().allFinite()) continue;
    ++finite;
    EXPECT_NEAR(q.norm(), 1.0, 1e-6);
  }
  EXPECT_GT(finite, trial.imu.size() / 2);
  EXPECT_THROW((void)io::read_broad_hdf5(test::shared_data("imu/broad/trials.json")), FileError);
}

TEST(RealImu, BroadOrientationFromAccelMagAndGyroStaysNearMotionCaptureTruth) {
  FEDNAV_REQUIRE_SHARED_DATA(kBroadSlowRotation);
  FEDNAV_REQUIRE_SHARED_DATA(kBroadFastTranslation);
  const auto slow = io::read_broad_hdf5(test::shared_data(kBroadSlowRotation));
  const auto fast = io::read_broad_hdf5(test::shared_data(kBroadFastTranslation));
  const OrientationError filtered_slow = run_broad(slow, OrientationFilterConfig{});
  const OrientationError filtered_fast = run_broad(fast, OrientationFilterConfig{});
  OrientationFilterConfig gyro_only;
  gyro_only.accel_gain = 0.0;
  gyro_only.mag_gain = 0.0;
  const OrientationError dead_reckoning = run_broad(fast, gyro_only);
  // Measured (docs/ins.md): 1.85°, 1.65°, 2.23° total RMSE. Madgwick with BROAD's common parameter
  // reaches 1.50° and 12.30° on these two trials (dlaidig/broad example_code/out).
  EXPECT_LT(filtered_slow.total, 3.0 * kDeg);
  EXPECT_LT(filtered_fast.total, 3.0 * kDeg);
  EXPECT_LT(dead_reckoning.total, 4.0 * kDeg);
  EXPECT_LT(filtered_slow.inclination, 2.5 * kDeg);
}

}  // namespace
}  // namespace fednav::ins
