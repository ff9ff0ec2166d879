// The federated navigator on synthetic truth (synthetic_scenario.hpp): consistency (NEES/NIS over
// Monte-Carlo runs), every main-filter mode, fault isolation, sensor subsets and bad input.
#include "fusion/synthetic_scenario.hpp"

#include <fednav/core/error.hpp>
#include <fednav/fusion/chi_square.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <tuple>

namespace fednav::fusion {
namespace {

using synthetic::Config;
using synthetic::Path;

// Mean NEES of the navigation errors [δp, δv, φ] (9 dof, 15-state model) over Monte-Carlo runs,
// checked against the two-sided 99 % band of the average of N χ²(9) variables at every second.
void expect_consistent(MainFilterMode mode, int runs, double duration, double min_fraction_inside, bool two_sided) {
  const int checkpoints = static_cast<int>(duration) - 5;  // every second from t = 5 s
  std::vector<double> nees_sum(checkpoints, 0.0);
  double nis_sum = 0.0;
  int nis_dof = 0, nis_count = 0;
  for (int r = 0; r < runs; ++r) {
    Config c;
    c.duration = duration;
    c.seed = 100 + r;
    c.path = r % 2 ? Path::kCircle : Path::kZigzag;
    const synthetic::Scenario sc = synthetic::make_scenario(c);
    NavigatorConfig nc = synthetic::matching_config(c, mode);
    nc.error_model = ins::ErrorModelKind::k15;
    nc.strapdown.hold_vertical = false;
    nc.faults.gate_probability = 0.0;  // no gating: the test is about the raw statistics
    nc.record_history = false;
    FederatedNavigator nav(nc, sc.initial);
    ins::InsState truth;
    const auto errors = synthetic::run(nav, sc, [&](const FederatedNavigator& n, const NavState& t) {
      const double time = t.time;
      const int i = static_cast<int>(std::lround(time)) - 5;
      if (i < 0 || i >= checkpoints || std::abs(time - std::round(time)) > 1e-9) return;
      truth = ins::from_nav_state(t);
      const Eigen::Matrix<double, 15, 1> e = ins::error_state_between(n.ins_state(), truth);
      const Eigen::MatrixXd P = n.covariance().topLeftCorner(9, 9);
      nees_sum[i] += e.head<9>().dot(P.ldlt().solve(e.head<9>()));
    });
    for (const FixReport& rep : errors.lidar_reports) {
      if (rep.outcome != FixOutcome::kUpdated) continue;
      nis_sum += rep.nis;
      nis_dof += rep.dof;
      ++nis_count;
    }
  }
  const double lo = chi_square_quantile(0.005, 9.0 * runs) / runs;
  const double hi = chi_square_quantile(0.995, 9.0 * runs) / runs;
  int inside = 0;
  double mean_nees = 0.0;
  for (double s : nees_sum) {
    const double m = s / runs;
    mean_nees += m / checkpoints;
    if ((m >= lo || !two_sided) && m <= hi) ++inside;
  }
  EXPECT_GE(static_cast<double>(inside) / checkpoints, min_fraction_inside)
      << to_string(mode) << ": mean NEES " << mean_nees << ", band [" << lo << ", " << hi << "]";
  if (two_sided) {
    EXPECT_GT(mean_nees, 9.0 * 0.5) << to_string(mode);
  }
  EXPECT_LT(mean_nees, 9.0 * 1.6) << to_string(mode);
  // NIS of the LiDAR updates: white for a consistent filter, so the band of the total is exact.
  ASSERT_GT(nis_count, 100);
  if (two_sided) {
    EXPECT_GT(nis_sum, chi_square_quantile(0.0005, nis_dof)) << to_string(mode);
  }
  EXPECT_LT(nis_sum, chi_square_quantile(0.9995, nis_dof)) << to_string(mode);
}

TEST(NavigatorConsistency, CentralizedNeesAndNisWithinChiSquareBounds) {
  expect_consistent(MainFilterMode::kCentralized, 8, 40.0, 0.75, true);
}

// Carlson's fusion-reset filter with local states is conservative (its β-split covariance is an
// upper bound): its NEES and NIS must not exceed the upper bounds.
TEST(NavigatorConsistency, ClassicFederatedIsNotOverconfident) {
  expect_consistent(MainFilterMode::kClassic, 8, 40.0, 0.95, false);
}

synthetic::RunErrors run_mode(const Config& c, MainFilterMode mode, bool lidar = true, bool visual = true,
                              FederatedNavigator** out = nullptr) {
  static std::unique_ptr<FederatedNavigator> keep;
  const synthetic::Scenario sc = synthetic::make_scenario(c);
  NavigatorConfig nc = synthetic::matching_config(c, mode);
  nc.use_lidar = lidar;
  nc.use_visual = visual;
  keep = std::make_unique<FederatedNavigator>(nc, sc.initial);
  synthetic::RunErrors e = synthetic::run(*keep, sc);
  if (out) *out = keep.get();
  return e;
}

bool all_finite(const FederatedNavigator& nav) {
  for (const NavState& s : nav.history()) {
    if (!s.T_world_body.translation().allFinite() || !s.v_world.allFinite() ||
        !s.T_world_body.rotation().quaternion().coeffs().allFinite()) {
      return false;
    }
  }
  return nav.covariance().allFinite();
}

TEST(Navigator, EveryModeRunsTheZigzagAndBeatsLidarOnly) {
  Config c;
  c.duration = 60.0;
  c.seed = 7;
  const double lidar_only = synthetic::mean(run_mode(c, MainFilterMode::kClassic, true, false).horizontal);
  EXPECT_GT(lidar_only, 0.05);  // the LiDAR drift is really there
  for (MainFilterMode mode : all_main_filter_modes()) {
    FederatedNavigator* nav = nullptr;
    const double err = synthetic::mean(run_mode(c, mode, true, true, &nav).horizontal);
    EXPECT_TRUE(all_finite(*nav)) << to_string(mode);
    // paper-wls with the consistent split of the local states diverges here (its β swing to the
    // floor and inflate the LiDAR filter 20x): only finiteness is asserted, docs/fusion.md has
    // the figures.
    if (mode == MainFilterMode::kPaperWls) continue;
    EXPECT_LT(err, 0.5) << to_string(mode);
    EXPECT_LT(err, 1.5 * lidar_only) << to_string(mode);
    EXPECT_NEAR(nav->scale_error(), c.scale_constant, 0.08) << to_string(mode);
  }
}

// A VO as precise as a metric velocity sensor (no scale error, 1 cm/s) holds most of the
// information on velocity, attitude and biases. Were the hybrid's dynamic β its share of every
// state, the LiDAR's would fall to the floor, its filter would be reset to 20x the fused covariance
// each epoch and lose track of its drift states (2.3x the centralised error, bench_fusion). With
// the shares of the position it keeps up with the centralised EKF.
TEST(Navigator, HybridKeepsUpWithTheCentralisedFilterWhenTheVoIsPrecise) {
  double hybrid = 0.0, centralised = 0.0, lidar_only = 0.0;
  for (unsigned seed : {11u, 12u, 13u}) {
    Config c;
    c.seed = seed;
    c.lidar_model = synthetic::LidarModel::kOdometry;
    c.fix_time_offset = 0.0025;
    c.scale_constant = c.scale_markov = 0.0;
    c.visual_noise = 0.01;
    const synthetic::Scenario sc = synthetic::make_scenario(c);
    const auto mean_error = [&](MainFilterMode mode, bool visual) {
      NavigatorConfig nc = synthetic::matching_config(c, mode);
      nc.visual.scale_constant_sigma = nc.visual.scale_markov_sigma = 1e-4;  // the scale is known
      nc.use_visual = visual;
      FederatedNavigator nav(nc, sc.initial);
      return synthetic::mean(synthetic::run(nav, sc).horizontal);
    };
    hybrid += mean_error(MainFilterMode::kHybrid, true);
    centralised += mean_error(MainFilterMode::kCentralized, true);
    lidar_only += mean_error(MainFilterMode::kClassic, false);
  }
  EXPECT_LT(centralised, 0.6 * lidar_only);  // the VO really carries that much
  EXPECT_LT(hybrid, 1.2 * centralised) << "hybrid " << hybrid / 3 << " m, centralised " << centralised / 3 << " m";
}

TEST(Navigator, CameraBlackoutExcludesSubFilterTwoAndReadmitsIt) {
  Config c;
  c.duration = 60.0;
  c.camera_blackout = {20.0, 20.0};
  const synthetic::Scenario sc = synthetic::make_scenario(c);
  FederatedNavigator nav(synthetic::matching_config(c, MainFilterMode::kAdaptive), sc.initial);
  std::vector<Health> during, after;
  std::size_t vi = 0, li = 0;
  double max_err = 0.0;
  for (std::size_t k = 0; k < sc.imu.size(); ++k) {
    nav.add_imu(sc.imu[k]);
    while (li < sc.lidar.size() && sc.lidar[li].time <= sc.imu[k].time + 1e-9) nav.add_lidar(sc.lidar[li++]);
    while (vi < sc.visual.size() && sc.visual[vi].time <= sc.imu[k].time + 1e-9) {
      const FixReport r = nav.add_visual(sc.visual[vi]);
      (sc.visual[vi].time < 40.0 ? during : after).push_back(r.health);
      ++vi;
    }
    max_err =
        std::max(max_err, (nav.state().T_world_body.translation() - sc.truth[k].T_world_body.translation()).norm());
  }
  EXPECT_EQ(during.back(), Health::kFlagged);
  EXPECT_EQ(after.back(), Health::kHealthy);
  EXPECT_EQ(nav.health(SubFilterKind::kLidar), Health::kHealthy);
  EXPECT_GE(nav.monitor(SubFilterKind::kVisual).stats().readmissions, 1u);
  EXPECT_LT(max_err, 0.6);
}

TEST(Navigator, UnflaggedLidarFaultIsCaughtByTheChiSquareTest) {
  Config c;
  c.duration = 60.0;
  c.lidar_degenerate = {20.0, 10.0};
  c.flag_degeneracy = false;  // the registration does not notice: its output slides at 0.2 m/s
  const auto with_fdi = run_mode(c, MainFilterMode::kAdaptive);
  Config reference = c;
  reference.lidar_degenerate = {};
  const auto clean = run_mode(reference, MainFilterMode::kAdaptive);
  std::size_t excluded = 0;
  for (const FixReport& r : with_fdi.lidar_reports) excluded += r.outcome == FixOutcome::kMonitored;
  EXPECT_GT(excluded, 20u);  // most of the fault's 100 fixes
  // without isolation the fused position would follow the 2 m slide; with it the error stays small
  const double worst = synthetic::percentile(with_fdi.horizontal, 1.0);
  EXPECT_LT(worst, 0.6);
  // isolation has a price: the slow slide passes the test and is taken into X_L; the test fires at
  // the jump back when the spell ends, and the excluded filter (no updates) keeps that X_L, which
  // decays only with τ: it stays on probation until ~56 s (VO + INS meanwhile) and then pulls the
  // fused position by what is left of it (measured: 2.75x the clean mean + 0.05)
  EXPECT_LT(synthetic::mean(with_fdi.horizontal), 3.0 * synthetic::mean(clean.horizontal) + 0.05);
}

TEST(Navigator, ExcludedLidarIsReadmittedOnTheRowsTheVoCrossChecks) {
  // The unflagged 0.2 m/s slide of the test above, in the centralised EKF: the windowed test fires
  // when the slide vanishes (30 s) and the LiDAR is excluded. From then on the only position
  // source is out and the INS aided by the VO dead-reckons its position, so the sound LiDAR's
  // position rows fail against it (NIS in the hundreds); judged on every row the LiDAR would stay
  // out until the end of the run (291 of the 291 fixes after 31 s excluded, mean error 35-60 s
  // 0.377 m against 0.083 m clean). The VO cross-checks only the velocity rows, which agree again
  // once the slide is over: re-admission is judged on them, and the re-entry update, which carries
  // the drift of the dead-reckoned position, is neither gated nor counted in the windowed test
  // (otherwise it is gated and re-excluded at once: 232 of 291 excluded, 0.350 m). With both:
  // 3 of 291, 0.084 m.
  Config c;
  c.duration = 60.0;
  c.lidar_degenerate = {20.0, 10.0};
  c.flag_degeneracy = false;
  const auto faulty = run_mode(c, MainFilterMode::kCentralized);
  Config reference = c;
  reference.lidar_degenerate = {};
  const auto clean = run_mode(reference, MainFilterMode::kCentralized);
  const auto sc = synthetic::make_scenario(c);
  std::size_t excluded_after = 0, fixes_after = 0;
  for (std::size_t i = 0; i < faulty.lidar_reports.size(); ++i) {
    if (sc.lidar[i].time < 31.0) continue;
    ++fixes_after;
    excluded_after += faulty.lidar_reports[i].outcome == FixOutcome::kMonitored;
  }
  auto mean_after = [&](const std::vector<double>& e) {
    std::vector<double> tail;
    for (std::size_t k = 0; k < e.size(); ++k) {
      if (sc.imu[k].time >= 35.0) tail.push_back(e[k]);
    }
    return synthetic::mean(tail);
  };
  EXPECT_LT(excluded_after, fixes_after / 10);
  EXPECT_LT(mean_after(faulty.horizontal), 2.0 * mean_after(clean.horizontal) + 0.05);
}

TEST(Navigator, CollapsedVoScaleIsCaughtByTheScaleTest) {
  // From 30 s the VO reports a tenth of its speed and does not notice; from 40 s to 60 s the LiDAR
  // is degenerate along x (a corridor), so along x only the VO and the INS are left — the case of
  // the simulated office zigzag. With a scale model loose enough for our real VO (σ_m 0.3, τ 30 s,
  // as the pipeline sets it) the χ² test cannot see the collapse: the wide scale prior explains the
  // innovations and the scale state follows it. The scale test flags the VO instead.
  Config c;
  c.duration = 90.0;
  c.scale_collapse = {30.0, 60.0};
  c.lidar_degenerate = {40.0, 20.0};
  const synthetic::Scenario sc = synthetic::make_scenario(c);
  auto run = [&](double max_scale_ratio, bool visual) {
    NavigatorConfig nc = synthetic::matching_config(c, MainFilterMode::kHybrid);
    nc.visual.scale_markov_sigma = 0.3;
    nc.visual.scale_tau = 30.0;
    nc.visual.velocity_noise = 0.15;
    nc.visual.max_scale_ratio = max_scale_ratio;
    nc.use_visual = visual;
    nc.record_history = false;
    FederatedNavigator nav(nc, sc.initial);
    const synthetic::RunErrors e = synthetic::run(nav, sc);
    std::size_t flagged_late = 0, late = 0;
    for (const FixReport& r : e.visual_reports) {
      if (r.outcome == FixOutcome::kIgnored) continue;
      ++late;
      flagged_late += r.outcome == FixOutcome::kFlagged;
    }
    return std::tuple{synthetic::mean(e.horizontal), nav.stats().scale_faults, flagged_late};
  };
  const auto [tested, faults, flagged] = run(3.0, true);
  const auto [untested, no_faults, unflagged] = run(0.0, true);
  const auto [lidar_only, unused, none] = run(3.0, false);
  EXPECT_GT(faults, 1000u);  // most of the 60 s × 28.6 Hz collapsed fixes
  EXPECT_EQ(no_faults, 0u);
  EXPECT_GT(flagged, 1000u);
  EXPECT_LT(tested, 1.2 * lidar_only) << "with the test " << tested << " m, LiDAR only " << lidar_only << " m";
  EXPECT_GT(untested, 1.5 * tested) << "without the test " << untested << " m, with it " << tested << " m";
  (void)unflagged;
  (void)unused;
  (void)none;
}

TEST(Navigator, ScaleTestLeavesAnOffsetButSteadyVoAlone) {
  // a VO 40 % slow from the start is a scale error the scale states model, not a collapse
  Config c;
  c.duration = 60.0;
  c.scale_constant = -0.4;
  const synthetic::Scenario sc = synthetic::make_scenario(c);
  NavigatorConfig nc = synthetic::matching_config(c, MainFilterMode::kHybrid);
  FederatedNavigator nav(nc, sc.initial);
  (void)synthetic::run(nav, sc);
  EXPECT_EQ(nav.stats().scale_faults, 0u);
  EXPECT_NEAR(nav.scale_error(), -0.4, 0.05);
}

TEST(Navigator, AFlaggedSensorHandsItsShareOfThePriorBack) {
  // A camera blackout from 42 s. In the reset modes the LiDAR filter holds only its share β_L of the
  // prior; fused alone, its covariance would become the global one and the VO filter's share
  // (≈ 0.65 here) would be lost: the horizontal σ would jump 1.7x at the first dark frame and the
  // position stay that uncertain after the blackout (mean error +53 % on this path against +9 %
  // for the centralised EKF). So the flagged filter's prior enters that fusion once.
  Config c;
  c.path = Path::kCircle;
  c.duration = 70.0;
  c.seed = 11;
  c.lidar_model = synthetic::LidarModel::kOdometry;
  c.camera_blackout = {42.0, 20.0};
  const synthetic::Scenario sc = synthetic::make_scenario(c);
  for (MainFilterMode mode : {MainFilterMode::kHybrid, MainFilterMode::kClassic, MainFilterMode::kCentralized}) {
    NavigatorConfig nc = synthetic::matching_config(c, mode);
    nc.record_history = false;
    FederatedNavigator nav(nc, sc.initial);
    double before = 0.0, after = 0.0;
    Health vo_after = Health::kHealthy;
    (void)synthetic::run(nav, sc, [&](const FederatedNavigator& n, const NavState& t) {
      const Eigen::MatrixXd P = n.covariance();
      const double sigma = std::sqrt(P(0, 0) + P(1, 1));
      if (std::abs(t.time - 41.9) < 1e-6) before = sigma;
      if (std::abs(t.time - 42.5) < 1e-6) {
        after = sigma;
        vo_after = n.health(SubFilterKind::kVisual);
      }
    });
    ASSERT_GT(before, 0.0);
    EXPECT_EQ(vo_after, Health::kFlagged) << to_string(mode);
    EXPECT_LT(after / before, 1.15) << to_string(mode) << ": σ " << before << " → " << after << " m";
  }
}

TEST(Navigator, RepeatedExclusionsDoNotDrainTheInformation) {
  // the LiDAR flags 1 s of every 4 s as degenerate and drops it: 15 exclusions and re-admissions.
  // A re-admission must hand the information back: a split at every re-entry took a share from
  // the filter that held it (no-reset modes: the VO filter never regains position information and
  // its position variance doubled at every re-admission; reset modes: the lone filter's local
  // states were drained): σ 3-7 m at the end instead of 0.2-0.7 m, mean errors up to 2.7 m.
  Config c;
  c.duration = 60.0;
  const synthetic::Scenario clean = synthetic::make_scenario(c);
  synthetic::Scenario flagged = clean;
  for (LidarFix& f : flagged.lidar) f.degenerate = std::fmod(f.time, 4.0) >= 2.0 && std::fmod(f.time, 4.0) < 3.0;
  for (MainFilterMode mode : all_main_filter_modes()) {
    NavigatorConfig nc = synthetic::matching_config(c, mode);
    nc.lidar.degenerate_handling = DegeneracyHandling::kDrop;
    nc.record_history = false;
    struct Outcome {
      double sigma = 0.0;  // horizontal position σ just before the last spell (57.99 s), m
      double error = 0.0;  // mean horizontal error, m
      std::size_t readmissions = 0;
      bool finite = true;
    };
    auto run = [&](const synthetic::Scenario& sc) {
      FederatedNavigator nav(nc, sc.initial);
      Outcome out;
      const synthetic::RunErrors e = synthetic::run(nav, sc, [&](const FederatedNavigator& n, const NavState& t) {
        if (std::abs(t.time - 57.99) < 1e-6) out.sigma = std::sqrt(n.covariance().topLeftCorner(2, 2).trace());
      });
      out.error = synthetic::mean(e.horizontal);
      out.readmissions = nav.monitor(SubFilterKind::kLidar).stats().readmissions;
      out.finite = all_finite(nav);
      return out;
    };
    const Outcome reference = run(clean);
    const Outcome dropped = run(flagged);
    std::cout << to_string(mode) << ": horizontal σ " << reference.sigma << " -> " << dropped.sigma << " m, mean error "
              << reference.error << " -> " << dropped.error << " m\n";
    EXPECT_TRUE(dropped.finite) << to_string(mode);
    // paper-wls as printed diverges with the consistent split of the local states (see above) and
    // the LiDAR is not re-admitted every time
    if (mode == MainFilterMode::kPaperWls) continue;
    EXPECT_GE(dropped.readmissions, 15u) << to_string(mode);
    // measured: centralized 1.06x, hybrid 1.3x, classic / classic-no-reset / adaptive 2.8-3.0x (the
    // federated modes still lose some information at each exclusion, docs/fusion.md); the split at
    // re-entry gave 14-26x
    EXPECT_LT(dropped.sigma, 4.0 * reference.sigma) << to_string(mode);
    EXPECT_LT(dropped.error, 3.0 * reference.error + 0.05) << to_string(mode);
  }
}

TEST(Navigator, WorksWithAnySubsetOfSensors) {
  Config c;
  c.duration = 40.0;
  FederatedNavigator* nav = nullptr;
  for (MainFilterMode mode : {MainFilterMode::kPaperWls, MainFilterMode::kAdaptive, MainFilterMode::kCentralized}) {
    const auto lidar_only = run_mode(c, mode, true, false, &nav);
    EXPECT_EQ(nav->health(SubFilterKind::kVisual), Health::kNotStarted) << to_string(mode);
    EXPECT_TRUE(all_finite(*nav));
    EXPECT_LT(synthetic::mean(lidar_only.horizontal), 0.5);
    const auto visual_only = run_mode(c, mode, false, true, &nav);
    EXPECT_EQ(nav->health(SubFilterKind::kLidar), Health::kNotStarted) << to_string(mode);
    EXPECT_TRUE(all_finite(*nav));
    // position is not observable from velocities: it drifts, but slowly (scale and noise only)
    EXPECT_LT(synthetic::mean(visual_only.horizontal), 1.0) << to_string(mode);
    EXPECT_LT((nav->state().v_world - synthetic::truth_at(c.path, 40.0).v).norm(), 0.1) << to_string(mode);
  }
}

TEST(Navigator, BadInputIsRefusedAndNoNanReachesTheOutput) {
  Config c;
  c.duration = 30.0;
  synthetic::Scenario sc = synthetic::make_scenario(c);
  // an IMU gap of 0.5 s, a duplicated sample, an out-of-order sample and a NaN sample
  std::vector<ImuSample> imu;
  for (std::size_t k = 0; k < sc.imu.size(); ++k) {
    const double t = sc.imu[k].time;
    if (t > 10.0 && t < 10.5) continue;
    imu.push_back(sc.imu[k]);
    if (k == 1000) imu.push_back(sc.imu[k]);
    if (k == 1500) imu.push_back(sc.imu[k - 3]);
    if (k == 2500) {
      ImuSample bad = sc.imu[k];
      bad.time += 0.001;
      bad.specific_force.x() = std::numeric_limits<double>::quiet_NaN();
      imu.push_back(bad);
    }
  }
  FederatedNavigator nav(synthetic::matching_config(c, MainFilterMode::kAdaptive), sc.initial);
  // a fix before any IMU sample
  EXPECT_EQ(nav.add_lidar(sc.lidar[0]).outcome, FixOutcome::kRefusedNoImu);
  std::size_t li = 0, vi = 0;
  std::vector<FixOutcome> refused;
  for (const ImuSample& s : imu) {
    nav.add_imu(s);
    while (li < sc.lidar.size() && sc.lidar[li].time <= s.time + 1e-9) {
      LidarFix fix = sc.lidar[li];
      if (li == 50) fix.p_nav.x() = std::numeric_limits<double>::infinity();
      if (li == 60) fix.covariance = -Eigen::Matrix<double, 9, 9>::Identity();  // not PD: configured noise used
      const FixOutcome o = nav.add_lidar(fix).outcome;
      if (li == 70) refused.push_back(nav.add_lidar(fix).outcome);  // duplicate
      if (li == 50 || li == 60) refused.push_back(o);
      ++li;
    }
    while (vi < sc.visual.size() && sc.visual[vi].time <= s.time + 1e-9) nav.add_visual(sc.visual[vi++]);
  }
  ASSERT_EQ(refused.size(), 3u);
  EXPECT_EQ(refused[0], FixOutcome::kRefusedNonFinite);
  EXPECT_EQ(refused[1], FixOutcome::kUpdated);
  EXPECT_EQ(refused[2], FixOutcome::kRefusedTime);
  EXPECT_GE(nav.stats().imu_refused, 3u);
  EXPECT_GT(nav.stats().refused[index(SubFilterKind::kLidar)],
            0u);  // fixes during the IMU gap are too far from the INS time
  EXPECT_TRUE(all_finite(nav));
  const Eigen::Vector3d err = nav.state().T_world_body.translation() - synthetic::truth_at(c.path, 30.0).p;
  EXPECT_LT(err.head<2>().norm(), 0.5);
  EXPECT_FALSE(nav.trajectory().empty());
}

// A robot standing still for 30 s in a corridor: the LiDAR odometry holds 0.9 m/s along the axis
// (flagged degenerate along x) and the accelerometer has an unestimated 0.02 m/s² bias along x.
// Zero-velocity updates hold the fused position (4-6 cm after 30 s); without them nothing tells the
// filter the robot is still and it ends 22 m off (the bias, and the fixes' pull along the axis).
double still_corridor_error(MainFilterMode mode, bool zupt) {
  NavigatorConfig nc;
  nc.mode = mode;
  nc.record_history = false;
  ins::InsState initial;
  FederatedNavigator nav(nc, initial);
  const double g = nc.strapdown.frame.gravity_constant;
  const double dt = 1.0 / 200.0;
  FixReport last_zupt;
  for (int k = 1; k <= 200 * 30; ++k) {
    const double t = k * dt;
    ImuSample s;
    s.time = t;
    s.specific_force = Eigen::Vector3d(0.02, 0.0, g);
    (void)nav.add_imu(s);
    if (k % 20 != 0) continue;  // 10 Hz fixes
    LidarFix fix;
    fix.time = t;
    fix.p_nav = Eigen::Vector3d(-0.9 * t, 0.0, 0.0);
    fix.v_nav = Eigen::Vector3d(-0.9, 0.0, 0.0);
    fix.degenerate = true;
    fix.degenerate_direction = Eigen::Vector3d::UnitX();
    (void)nav.add_lidar(fix);
    if (zupt) last_zupt = nav.add_zero_velocity(t);
  }
  if (zupt) {
    EXPECT_EQ(last_zupt.outcome, FixOutcome::kUpdated);
  }
  return nav.state().T_world_body.translation().head<2>().norm();
}

TEST(Navigator, ZeroVelocityUpdatesHoldAStandingRobot) {
  for (MainFilterMode mode : {MainFilterMode::kCentralized, MainFilterMode::kClassic, MainFilterMode::kHybrid}) {
    SCOPED_TRACE(to_string(mode));
    EXPECT_LT(still_corridor_error(mode, true), 0.1);
    EXPECT_GT(still_corridor_error(mode, false), 5.0);  // 22 m
  }
  // refused like a fix: before any IMU sample, and out of order
  FederatedNavigator nav(NavigatorConfig{}, ins::InsState{});
  EXPECT_EQ(nav.add_zero_velocity(0.0).outcome, FixOutcome::kRefusedNoImu);
}

// A robot driving straight east at 0.4 m/s on a perfect IMU, the INS started with a 0.15 m/s
// sideways (north) velocity error and no sensor: the non-holonomic constraint removes the sideways
// error and leaves the forward speed alone; without it the error stays and the position runs off.
double sideways_error_after(double seconds, bool constrained) {
  NavigatorConfig nc;
  nc.mode = MainFilterMode::kHybrid;
  nc.record_history = false;
  nc.use_lidar = nc.use_visual = false;
  nc.initial.velocity = 0.2;  // the filter is told how wrong its start is
  ins::InsState initial;
  initial.v_nav = Eigen::Vector3d(0.4, 0.15, 0.0);
  FederatedNavigator nav(nc, initial);
  const double g = nc.strapdown.frame.gravity_constant;
  for (int k = 1; k <= static_cast<int>(200 * seconds); ++k) {
    ImuSample s;
    s.time = k / 200.0;
    s.specific_force = Eigen::Vector3d(0.0, 0.0, g);
    (void)nav.add_imu(s);
    if (constrained && k % 20 == 0) {
      EXPECT_EQ(nav.add_nonholonomic(s.time).outcome, FixOutcome::kUpdated);
    }
  }
  EXPECT_NEAR(nav.state().v_world.x(), 0.4, 0.01);
  return std::abs(nav.state().v_world.y());
}

TEST(Navigator, NonholonomicConstraintRemovesSidewaysVelocity) {
  EXPECT_LT(sideways_error_after(10.0, true), 0.01);
  EXPECT_NEAR(sideways_error_after(10.0, false), 0.15, 1e-6);
  FederatedNavigator nav(NavigatorConfig{}, ins::InsState{});
  EXPECT_EQ(nav.add_nonholonomic(0.0).outcome, FixOutcome::kRefusedNoImu);
}

TEST(Navigator, RejectsInconsistentConfig) {
  NavigatorConfig nc;
  nc.strapdown.hold_vertical = false;  // the 12-state model has no vertical channel
  EXPECT_THROW(FederatedNavigator(nc, ins::InsState{}), Error);
  nc = NavigatorConfig{};
  nc.main.classic_beta_lidar = 0.0;
  nc.mode = MainFilterMode::kClassic;
  EXPECT_THROW(FederatedNavigator(nc, ins::InsState{}), Error);
  nc = NavigatorConfig{};
  nc.zupt_sigma = 0.0;
  EXPECT_THROW(FederatedNavigator(nc, ins::InsState{}), Error);
  nc = NavigatorConfig{};
  nc.nonholonomic_sigma = -1.0;
  EXPECT_THROW(FederatedNavigator(nc, ins::InsState{}), Error);
  nc = NavigatorConfig{};
  nc.visual.scale_test_window = 0;
  EXPECT_THROW(FederatedNavigator(nc, ins::InsState{}), Error);
}

}  // namespace
}  // namespace fednav::fusion
