// The strapdown INS and its error model: cost and accuracy, and the real-IMU figures of docs/ins.md.
//  1. Propagation cost (ns/sample, median of 7 runs over 60 s at 200 Hz) of the three-sample scheme
//     against a one-sample mechanisation (R ← R exp(ω̄T), v += (R f̄ + g)T, trapezoid position) run
//     in the same process, with the accuracy each reaches on the same analytic motion.
//  2. Error model + discretisation cost (µs/call, median): 12- and 15-state, Van Loan and first order.
//  3. Real IMUs (../shared/data/imu): EuRoC V1_01 levelling and 10 s free-inertial drift, BROAD
//     orientation RMSE beside the Madgwick figures that dlaidig/broad publishes.
//   build/bench/bench_ins [--data DIR]   (DIR: the shared recordings, ../shared/data by default)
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

#include <CLI/CLI.hpp>

#include "bench_common.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

using namespace fednav;
using namespace fednav::ins;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

double median_seconds(int repeats, const std::function<void()>& fn) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto a = std::chrono::steady_clock::now();
    fn();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  return upper_median(std::move(t), 0.0);
}

// Analytic motion (as tests/ins/analytic_motion.hpp): sines in position and Z-Y-X angles.
struct Motion {
  double p(int i, double t) const { return A[i] * std::sin(W[i] * t + P[i]) + V[i] * t; }
  double dp(int i, double t) const { return A[i] * W[i] * std::cos(W[i] * t + P[i]) + V[i]; }
  double ddp(int i, double t) const { return -A[i] * W[i] * W[i] * std::sin(W[i] * t + P[i]); }
  // i = 3, 4, 5: yaw, pitch, roll
  InsState state(double t) const {
    InsState s;
    s.time = t;
    s.R_nav_body = from_euler_zyx({p(3, t), p(4, t), p(5, t)});
    for (int i = 0; i < 3; ++i) {
      s.p_nav(i) = p(i, t);
      s.v_nav(i) = dp(i, t);
    }
    return s;
  }
  ImuSample imu(double t) const {
    const double y = p(3, t), pi = p(4, t), r = p(5, t), yd = dp(3, t), pd = dp(4, t), rd = dp(5, t);
    ImuSample s;
    s.time = t;
    s.angular_velocity = {rd - yd * std::sin(pi), pd * std::cos(r) + yd * std::cos(pi) * std::sin(r),
                          -pd * std::sin(r) + yd * std::cos(pi) * std::cos(r)};
    const Eigen::Vector3d a(ddp(0, t), ddp(1, t), ddp(2, t) + 9.80665);
    s.specific_force = from_euler_zyx({y, pi, r}).inverse() * a;
    return s;
  }
  double A[6] = {2.0, 1.5, 0.3, 0.8, 0.2, 0.25};
  double W[6] = {0.5, 0.4, 0.7, 0.3, 0.9, 1.1};
  double P[6] = {0.0, 1.0, 0.5, 0.0, 0.4, 0.3};
  double V[6] = {0.3, 0.1, 0.0, 0.2, 0.0, 0.0};
};

// The one-sample baseline mechanisation.
InsState one_sample(const std::vector<ImuSample>& imu, InsState s) {
  const Eigen::Vector3d g(0, 0, -9.80665);
  for (std::size_t k = 1; k < imu.size(); ++k) {
    const double T = imu[k].time - imu[k - 1].time;
    const Eigen::Vector3d w = 0.5 * (imu[k].angular_velocity + imu[k - 1].angular_velocity);
    const Eigen::Vector3d f = 0.5 * (imu[k].specific_force + imu[k - 1].specific_force);
    const Eigen::Vector3d v0 = s.v_nav;
    s.v_nav += (s.R_nav_body * f + g) * T;
    s.p_nav += 0.5 * (v0 + s.v_nav) * T;
    s.R_nav_body = s.R_nav_body * SO3::exp(w * T);
  }
  s.time = imu.back().time;
  return s;
}

void bench_propagation() {
  const Motion m;
  std::vector<ImuSample> imu;
  for (int k = 0; k <= 12000; ++k) imu.push_back(m.imu(k * 0.005));
  InsState ours;
  const double t_ours = median_seconds(7, [&] {
    Strapdown ins(StrapdownConfig{}, m.state(0.0));
    for (const auto& s : imu) ins.propagate(s);
    ours = ins.state();
  });
  InsState base;
  const double t_base = median_seconds(7, [&] { base = one_sample(imu, m.state(0.0)); });
  const InsState truth = m.state(60.0);
  const double n = static_cast<double>(imu.size());
  std::printf("propagation, 60 s at 200 Hz (median of 7):\n");
  std::printf("  three-sample strapdown  %7.1f ns/sample   position error %.2e m, attitude %.2e rad\n",
              t_ours / n * 1e9, (ours.p_nav - truth.p_nav).norm(),
              (ours.R_nav_body * truth.R_nav_body.inverse()).angle());
  std::printf("  one-sample baseline     %7.1f ns/sample   position error %.2e m, attitude %.2e rad\n",
              t_base / n * 1e9, (base.p_nav - truth.p_nav).norm(),
              (base.R_nav_body * truth.R_nav_body.inverse()).angle());
  std::printf("  cost ratio ours/baseline %.2f\n", t_ours / t_base);
}

void bench_error_model() {
  const Motion m;
  const InsState s = m.state(3.0);
  const ImuSample imu = m.imu(3.0);
  std::printf("error model (median of 7 x 2000 calls):\n");
  for (ErrorModelKind kind : {ErrorModelKind::k12, ErrorModelKind::k15}) {
    double sink = 0.0;
    const double t_make = median_seconds(7, [&] {
      for (int i = 0; i < 2000; ++i) sink += make_error_model(kind, s, imu, ImuNoise{}).F(0, 0);
    });
    const auto model = make_error_model(kind, s, imu, ImuNoise{});
    const double t_vl = median_seconds(7, [&] {
      for (int i = 0; i < 2000; ++i) sink += discretize_van_loan(model, 0.005).Qd(0, 0);
    });
    const double t_fo = median_seconds(7, [&] {
      for (int i = 0; i < 2000; ++i) sink += discretize_first_order(model, 0.005).Qd(0, 0);
    });
    std::printf("  %d-state: make %.2f us, Van Loan %.2f us, first order %.2f us (Van Loan / first order %.1f)%s\n",
                error_state_size(kind), t_make / 2000 * 1e6, t_vl / 2000 * 1e6, t_fo / 2000 * 1e6, t_vl / t_fo,
                sink == 12345.0 ? "!" : "");
  }
}

const NavState& state_at(const std::vector<NavState>& gt, Time t) {
  std::size_t i = 0;
  while (i + 1 < gt.size() && gt[i].time < t) ++i;
  return gt[i];
}

// Free-inertial 10 s from state s on EuRoC's IMU: position and attitude error against vicon2gt, and
// the noise-only 1σ of the 15-state error model with the sensor.yaml figures and with imu_utils'
// Allan figures (allan_variance_imu_utils/16448_imu_param.yaml, avg-axis).
void euroc_drift(const std::vector<ImuSample>& imu, const std::vector<NavState>& gt, const StrapdownConfig& config,
                 const InsState& s, const char* label) {
  Strapdown ins(config, s);
  std::size_t k = 0;
  while (imu[k].time < s.time) ++k;
  ImuSample first = imu[k];
  first.time = s.time;
  ins.propagate(first);
  if (imu[k].time <= s.time) ++k;
  const NavState& end = state_at(gt, s.time + 10.0);
  ImuNoise allan;
  allan.gyro_noise_density = 1.8582e-4;
  allan.gyro_bias_random_walk = 7.2452e-5;
  allan.accel_noise_density = 1.9862e-3;
  allan.accel_bias_random_walk = 1.2148e-3;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(15, 15);
  Eigen::MatrixXd P_allan = P;
  for (; imu[k].time <= end.time; ++k) {
    const double dt = imu[k].time - ins.state().time;
    const auto d = discretize_van_loan(
        make_error_model(ErrorModelKind::k15, ins.state(), *ins.last_sample(), euroc_adis16448_noise(), config.frame),
        dt);
    const auto da = discretize_van_loan(
        make_error_model(ErrorModelKind::k15, ins.state(), *ins.last_sample(), allan, config.frame), dt);
    P = d.Phi * P * d.Phi.transpose() + d.Qd;
    P_allan = da.Phi * P_allan * da.Phi.transpose() + da.Qd;
    ins.propagate(imu[k]);
  }
  std::printf(
      "  %-34s 10 s: position error %.2f m, attitude error %.2f deg; noise-only 1-sigma %.2f m, %.3f deg"
      " (Allan figures: %.2f m, %.3f deg)\n",
      label, (ins.state().p_nav - end.T_world_body.translation()).norm(),
      (ins.state().R_nav_body * end.T_world_body.rotation().inverse()).angle() * kDeg,
      std::sqrt(P.block<3, 3>(0, 0).trace()), std::sqrt(P.block<3, 3>(6, 6).trace()) * kDeg,
      std::sqrt(P_allan.block<3, 3>(0, 0).trace()), std::sqrt(P_allan.block<3, 3>(6, 6).trace()) * kDeg);
}

void bench_euroc(const std::string& data) {
  const std::string dir = data + "/imu/euroc_V1_01_easy/";
  if (!std::filesystem::exists(dir + "imu0_data.csv")) {
    std::printf("EuRoC: %s missing, skipped\n", dir.c_str());
    return;
  }
  const auto imu = io::read_imu_csv(dir + "imu0_data.csv");
  const auto gt = io::read_groundtruth_csv(dir + "groundtruth_V1_01_easy_vicon2gt_20hz.csv");
  const auto rows = io::parse_numeric_table(io::read_text_file(dir + "groundtruth_V1_01_easy_vicon2gt_20hz.csv"), "gt");
  StillDetectorConfig sc;
  sc.accel_std_max = 0.6;
  sc.gyro_std_max = 0.1;
  sc.gravity = 9.81;
  const TimeInterval w = detect_still_intervals(imu, sc).front();
  const LevellingResult lv = level(imu, w);
  const SO3 R_true = state_at(gt, 0.5 * (w.begin + w.end)).T_world_body.rotation();
  const EulerZYX e = to_euler_zyx(R_true);
  const Eigen::Vector3d up = R_true.inverse() * Eigen::Vector3d::UnitZ();
  const double tilt = std::acos(std::clamp(up.dot(lv.mean_specific_force.normalized()), -1.0, 1.0));
  const Eigen::Vector3d bias_gt(rows.front().values[11], rows.front().values[12], rows.front().values[13]);
  std::printf("EuRoC V1_01 (ADIS16448): still window %.2f..%.2f s after the first sample\n", w.begin - imu[0].time,
              w.end - imu[0].time);
  std::printf(
      "  levelling vs vicon2gt: tilt %.2f deg, roll %.2f deg, pitch %.2f deg; gyro bias diff %.2e rad/s (|b| %.3f)\n",
      tilt * kDeg, wrap_angle(lv.roll - e.roll) * kDeg, wrap_angle(lv.pitch - e.pitch) * kDeg,
      (lv.mean_angular_velocity - bias_gt).norm(), bias_gt.norm());
  StrapdownConfig config;
  config.frame.gravity_constant = 9.81;
  // Free-inertial 10 s: (a) from our alignment at the end of the still window, (b) from the vicon2gt
  // state and biases at later starts, in flight.
  const NavState& start = state_at(gt, w.end);
  InsState aligned;
  aligned.time = start.time;
  aligned.p_nav = start.T_world_body.translation();
  aligned.R_nav_body = from_euler_zyx({to_euler_zyx(start.T_world_body.rotation()).yaw, lv.pitch, lv.roll});
  aligned.gyro_bias = lv.mean_angular_velocity;
  euroc_drift(imu, gt, config, aligned, "aligned at the still end (v = 0)");
  std::printf("    (the levelling tilt alone predicts 1/2 g tilt t^2 = %.2f m)\n", 0.5 * 9.81 * tilt * 100.0);
  for (double offset : {20.0, 40.0, 60.0, 80.0, 100.0, 120.0}) {
    std::size_t g = 0;
    while (gt[g].time < imu[0].time + offset) ++g;
    InsState s = from_nav_state(gt[g]);
    const auto& r = rows[g].values;
    s.gyro_bias = {r[11], r[12], r[13]};
    s.accel_bias = {r[14], r[15], r[16]};
    char label[64];
    std::snprintf(label, sizeof label, "from vicon2gt state at +%.0f s", offset);
    euroc_drift(imu, gt, config, s, label);
  }
}

void bench_broad(const std::string& data) {
  // Madgwick, common (TAGP) beta = 0.12, total / heading / inclination RMSE in degrees, from
  // dlaidig/broad example_code/out/results_madgwick_average_rmse.json (commit afbaa4d7).
  struct Trial {
    const char* name;
    double madgwick[3];
  };
  const Trial trials[] = {{"02_undisturbed_slow_rotation_B", {1.50, 1.26, 0.80}},
                          {"10_undisturbed_slow_translation_A", {3.57, 1.71, 3.13}},
                          {"15_undisturbed_fast_translation_A", {12.30, 11.41, 4.62}},
                          {"30_disturbed_stationary_magnet_C", {5.57, 1.81, 5.26}}};
  std::printf("BROAD orientation RMSE over the scored samples, deg (total / heading / inclination):\n");
  for (const Trial& t : trials) {
    const std::string path = data + "/imu/broad/" + t.name + ".hdf5";
    if (!std::filesystem::exists(path)) {
      std::printf("  %s missing, skipped\n", path.c_str());
      continue;
    }
    const auto trial = io::read_broad_hdf5(path);
    std::size_t first_move = 0;
    while (!trial.movement[first_move]) ++first_move;
    const TimeInterval still{0.0, trial.imu[first_move].time - 1.0};
    const SO3 R0 = attitude_from_accel_mag(trial.imu, trial.mag, still);
    const Eigen::Vector3d bias = level(trial.imu, still).mean_angular_velocity;
    auto run = [&](const OrientationFilterConfig& c) {
      OrientationFilter f(c, R0, bias);
      std::vector<OrientationError> errors;
      for (std::size_t k = 0; k < trial.imu.size(); ++k) {
        f.update(trial.imu[k], &trial.mag[k]);
        if (trial.movement[k] && trial.opt_quat[k].coeffs().allFinite()) {
          errors.push_back(orientation_error(f.R_nav_body(), SO3(trial.opt_quat[k])));
        }
      }
      return rms(errors);
    };
    OrientationFilterConfig gyro_only;
    gyro_only.accel_gain = 0.0;
    gyro_only.mag_gain = 0.0;
    const OrientationError a = run(gyro_only);
    const OrientationError b = run(OrientationFilterConfig{});
    std::printf(
        "  %-34s gyro-only %5.2f / %5.2f / %5.2f   filter %5.2f / %5.2f / %5.2f   Madgwick %5.2f / %5.2f / %5.2f\n",
        t.name, a.total * kDeg, a.heading * kDeg, a.inclination * kDeg, b.total * kDeg, b.heading * kDeg,
        b.inclination * kDeg, t.madgwick[0], t.madgwick[1], t.madgwick[2]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string data = bench::shared_data_dir();
  CLI::App app{"The strapdown INS and its error model: cost and accuracy, and the real-IMU figures of docs/ins.md"};
  app.add_option("--data", data, "the shared recordings (imu/...)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    bench_propagation();
    bench_error_model();
    bench_euroc(data);
    bench_broad(data);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_ins: %s\n", e.what());
    return 1;
  }
  return 0;
}
