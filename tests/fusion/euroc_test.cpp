// The filters on a real IMU: the EuRoC V1_01 ADIS16448 log with position, velocity and attitude
// fixes made from the ground truth with known noise, standing in for LiDAR and VO. The truth is
// OpenVINS' vicon2gt re-estimate (20 Hz, with velocity): the original ASL ground truth's
// orientation is off by a few degrees (MANIFEST.md), which the filters see as a 0.4 m/s²
// accelerometer bias fighting the position fixes. The
// 15-state model (the MAV flies in 3D). The errors must stay near the fix noise and the NEES
// reasonable, although the IMU's real errors (biases of up to 0.08 rad/s, vibration) are not
// simulated ones.
#include "support/random.hpp"
#include "support/test_data.hpp"

#include <fednav/core/error.hpp>
#include <fednav/fusion/federated_navigator.hpp>
#include <fednav/io/imu_csv.hpp>
#include <fednav/io/text_table.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

namespace fednav::fusion {
namespace {

constexpr const char* kImu = "imu/euroc_V1_01_easy/imu0_data.csv";
constexpr const char* kTruth = "imu/euroc_V1_01_easy/groundtruth_V1_01_easy_vicon2gt_20hz.csv";

struct TruthRow {
  Time time = 0.0;
  Eigen::Vector3d p, v;
  SO3 R;
};

// `time(ns),px,py,pz,qw,qx,qy,qz,vx,vy,vz,...`
std::vector<TruthRow> read_truth(const std::string& path) {
  std::vector<TruthRow> rows;
  const std::string text = io::read_text_file(path);  // the rows' string_views point into it
  for (const io::TableRow& r : io::parse_numeric_table(text, path)) {
    if (r.values.size() < 11) throw Error(path + ": short row");
    TruthRow t;
    t.time = from_nanoseconds(io::parse_integer_field(r.first, path, r.line));
    t.p = {r.values[1], r.values[2], r.values[3]};
    t.R = SO3(Eigen::Quaterniond(r.values[4], r.values[5], r.values[6], r.values[7]));
    t.v = {r.values[8], r.values[9], r.values[10]};
    rows.push_back(t);
  }
  return rows;
}

// Linear in p and v, geodesic in R; nothing outside the rows.
std::optional<TruthRow> truth_at(const std::vector<TruthRow>& rows, Time t) {
  const auto it = std::lower_bound(rows.begin(), rows.end(), t, [](const TruthRow& r, Time x) { return r.time < x; });
  if (it == rows.begin() || it == rows.end()) return std::nullopt;
  const TruthRow& a = *(it - 1);
  const TruthRow& b = *it;
  const double s = (t - a.time) / (b.time - a.time);
  return TruthRow{t, (1 - s) * a.p + s * b.p, (1 - s) * a.v + s * b.v, SO3::interpolate(a.R, b.R, s)};
}

struct EurocResult {
  double rms_position = 0.0;    ///< 3D, m
  double rms_horizontal = 0.0;  ///< m
  double mean_nees = 0.0;       ///< over [δp, δv], 6 dof
  std::size_t epochs = 0;
};

EurocResult run_euroc(MainFilterMode mode, double seconds) {
  const std::vector<ImuSample> imu = io::read_imu_csv(test::shared_data(kImu));
  const std::vector<TruthRow> gt = read_truth(test::shared_data(kTruth));
  std::size_t k0 = 0;
  while (k0 < imu.size() && imu[k0].time < gt.front().time + 1.0) ++k0;
  const Time t0 = imu[k0].time;
  const TruthRow start = *truth_at(gt, t0);
  ins::InsState initial;  // at the true pose and velocity, biases unknown (zero)
  initial.time = t0;
  initial.R_nav_body = start.R;
  initial.p_nav = start.p;
  initial.v_nav = start.v;

  NavigatorConfig config;
  config.mode = mode;
  config.error_model = ins::ErrorModelKind::k15;
  config.strapdown.hold_vertical = false;
  // The sensor.yaml figures describe the IMU at rest; in flight the rotor vibration raises the
  // white noise by an order of magnitude, and VIO systems run EuRoC with ~10-20x the figures
  // (e.g. VINS-Mono's euroc config). With the raw figures the filters are overconfident (NEES in
  // the hundreds), with 10x they are consistent.
  config.imu_noise = ins::euroc_adis16448_noise();
  config.imu_noise.accel_noise_density *= 10.0;
  config.imu_noise.gyro_noise_density *= 10.0;
  config.initial.position = 0.01;
  config.initial.velocity = 0.05;
  config.initial.tilt = 0.02;
  config.initial.heading = 0.02;
  config.initial.accel_bias = 0.2;
  config.initial.gyro_bias = 0.1;
  config.lidar.position_drift_sigma = 0.01;  // the stand-in fixes have white errors only
  config.lidar.velocity_drift_sigma = 0.01;
  config.lidar.attitude_drift_sigma = 0.005;
  config.visual.scale_constant_sigma = 0.1;
  config.record_history = false;
  // Keeping the local marginals at a reset: with the consistent split the classic and paper-wls
  // modes lose the position here (0.24-0.5 m RMS), see docs/fusion.md.
  config.main.split_local_states = false;

  constexpr double kPosNoise = 0.02, kVelNoise = 0.05, kAttNoise = 0.01, kVoNoise = 0.05, kScale = 0.05;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> N(0.0, 1.0);
  auto randn3 = [&] { return test::draw3(N, rng); };
  FederatedNavigator nav(config, initial);
  EurocResult out;
  double sum_p2 = 0.0, sum_h2 = 0.0, sum_nees = 0.0;
  for (std::size_t k = k0; k < imu.size() && imu[k].time < t0 + seconds; ++k) {
    nav.add_imu(imu[k]);
    const Time t = imu[k].time;
    const std::optional<TruthRow> truth = truth_at(gt, t);
    if (!truth) break;
    const Eigen::Vector3d* vel = &truth->v;
    const std::size_t i = k - k0;
    if (i > 0 && i % 20 == 0) {  // 10 Hz "LiDAR"
      LidarFix fix;
      fix.time = t;
      fix.p_nav = truth->p + kPosNoise * randn3();
      fix.v_nav = *vel + kVelNoise * randn3();
      fix.R_nav_body = truth->R * SO3::exp(kAttNoise * randn3());
      Eigen::Matrix<double, 9, 1> sigma;
      sigma << kPosNoise, kPosNoise, kPosNoise, kVelNoise, kVelNoise, kVelNoise, kAttNoise, kAttNoise, kAttNoise;
      fix.covariance = sigma.array().square().matrix().asDiagonal();
      nav.add_lidar(fix);
    }
    if (i > 0 && i % 7 == 0) {  // ~30 Hz "VO": body velocity up to scale
      VisualFix fix;
      fix.time = t;
      fix.velocity = (1.0 + kScale) * (truth->R.inverse() * *vel) + kVoNoise * randn3();
      fix.covariance = Eigen::Matrix3d::Identity() * kVoNoise * kVoNoise;
      nav.add_visual(fix);
    }
    if (i > 2000 && i % 20 == 10) {  // score after 10 s of convergence, between fixes
      const Eigen::Vector3d dp = nav.ins_state().p_nav - truth->p;
      const Eigen::Vector3d dv = nav.ins_state().v_nav - *vel;
      Eigen::Matrix<double, 6, 1> e;
      e << dp, dv;
      const Eigen::MatrixXd P = nav.covariance().topLeftCorner(6, 6);
      sum_p2 += dp.squaredNorm();
      sum_h2 += dp.head<2>().squaredNorm();
      sum_nees += e.dot(P.ldlt().solve(e));
      ++out.epochs;
    }
  }
  out.rms_position = std::sqrt(sum_p2 / out.epochs);
  out.rms_horizontal = std::sqrt(sum_h2 / out.epochs);
  out.mean_nees = sum_nees / out.epochs;
  return out;
}

TEST(EurocRealImu, FiltersKeepTheErrorNearTheFixNoise) {
  FEDNAV_REQUIRE_SHARED_DATA(kImu);
  FEDNAV_REQUIRE_SHARED_DATA(kTruth);
  for (MainFilterMode mode : all_main_filter_modes()) {
    const EurocResult r = run_euroc(mode, 140.0);
    ASSERT_GT(r.epochs, 500u);
    std::cout << to_string(mode) << ": rms 3D " << r.rms_position << " m, horizontal " << r.rms_horizontal
              << " m, mean NEES(6) " << r.mean_nees << "\n";
    // position fixes of 2 cm per axis at 10 Hz: the filtered 3D error stays at that level
    EXPECT_LT(r.rms_position, 0.05) << to_string(mode);
    EXPECT_LT(r.mean_nees, 6.0 * 3.0) << to_string(mode);
  }
}

}  // namespace
}  // namespace fednav::fusion
