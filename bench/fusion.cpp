// Comparison of the main-filter modes on the synthetic zigzag and circle paths of the fusion tests
// (tests/fusion/synthetic_scenario.hpp, drifting LiDAR odometry, fixes stamped between IMU samples):
// horizontal error (mean, 95th percentile; medians over seeds) without faults, with a 20 s camera
// blackout and with a 10 s LiDAR degeneracy, beside LiDAR-only and VO-only (INS + that sub-filter),
// and the cost of the fusion per second of data. Every method runs on the same data (same seeds).
//
//   build/bench/bench_fusion [--seeds 5] [--duration 120] [--only NAME] [--first-seed 1]
//                            [--heading-walk RAD_PER_SQRT_M] [--position-walk M_PER_SQRT_M]
//                            [--lidar-velocity-sigma M_PER_S] [--vo-noise M_PER_S] [--vo-scale-error C,M]
//                            [--metric-velocity] [--map-lidar TAU,SIGMA] [--trade-off]
// (the walks change the odometry's, e.g. 0 to see what the heading walk costs; lidar_velocity_sigma
// is the σ the filters give the odometry's velocity rows, e.g. 10 to leave its velocity unused;
// --vo-noise and --vo-scale-error change the VO's white noise and its scale error, constant C and
// Markov σ M, which the filters then model; --metric-velocity makes it a metric velocity sensor, no
// scale error and the filters told so: what the monocular scale costs; --map-lidar replaces the
// odometry by a LiDAR of bounded error (Gauss-Markov, τ s, σ m); --trade-off prints, instead of the
// mode table, the "half the LiDAR-only error" target against the camera-blackout target for a
// ladder of VOs and three LiDARs, LiDAR-only, hybrid and centralised only)
// (the hybrid's one tuned setting, hybrid_consistency_probability, was chosen on seeds 1-3; quote
// figures from other seeds, e.g. --first-seed 11)
#include "fusion/synthetic_scenario.hpp"

#include <CLI/CLI.hpp>

#include "bench_common.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using namespace fednav;
using namespace fednav::fusion;

struct Method {
  std::string name;
  MainFilterMode mode;
  bool lidar = true;
  bool visual = true;
  bool split_local = true;  ///< MainFilterConfig::split_local_states
  DegeneracyHandling degeneracy = DegeneracyHandling::kInflate;
};

struct Fault {
  std::string name;
  synthetic::Window camera;
  synthetic::Window lidar;
};

struct Figures {
  double mean = 0.0, p95 = 0.0;
  double window_mean = 0.0;  ///< mean error inside the fault window (median over seeds)
};

struct Timing {
  double imu_seconds = 0.0, fix_seconds = 0.0, data_seconds = 0.0;
  std::size_t imu = 0, fixes = 0;
};

// What the runs change in the scenario and the filters (the walks and the --vo-* options).
struct Options {
  int first_seed = 1;
  double heading_walk = synthetic::Config{}.odometry_heading_walk;
  double position_walk = synthetic::Config{}.odometry_position_walk;
  double lidar_velocity_sigma = 0.0;  ///< > 0: overrides the filters' LiDAR velocity noise
  double vo_noise = -1.0;             ///< ≥ 0: overrides the scenario's VO white noise
  bool vo_scale_given = false;        ///< --vo-scale-error: the two below override the scenario's
  double vo_scale_constant = 0.0;     ///< the VO's constant scale error
  double vo_scale_markov = 0.0;       ///< the σ of its Markov part
  bool metric_velocity = false;       ///< the VO has no scale error, and the filters know it
  /// --map-lidar: the LiDAR is a map-based localisation, not an odometry: its error is bounded, a
  /// Gauss-Markov process of correlation time map_tau and stationary σ map_sigma (and the filters
  /// are told so) instead of a walk with the distance
  bool map_lidar = false;
  double map_tau = 5.0;    ///< s
  double map_sigma = 0.1;  ///< m
};

// The VO of the scenario as the --vo-* and --metric-velocity options change it.
void apply_vo_options(const Options& o, synthetic::Config& c) {
  if (o.vo_noise >= 0.0) c.visual_noise = o.vo_noise;
  if (o.vo_scale_given) {
    c.scale_constant = o.vo_scale_constant;
    c.scale_markov = o.vo_scale_markov;
  }
  if (o.metric_velocity) c.scale_constant = c.scale_markov = 0.0;
}

Figures run(const Method& m, synthetic::Path path, const Fault& fault, int seeds, double duration, const Options& o,
            Timing* timing) {
  std::vector<double> means, p95s, window_means;
  for (int s = o.first_seed; s < o.first_seed + seeds; ++s) {
    synthetic::Config c;
    c.path = path;
    c.duration = duration;
    c.seed = static_cast<unsigned>(s);
    c.camera_blackout = fault.camera;
    c.lidar_degenerate = fault.lidar;
    c.lidar_model = o.map_lidar ? synthetic::LidarModel::kGaussMarkov : synthetic::LidarModel::kOdometry;
    if (o.map_lidar) {
      c.lidar_tau = o.map_tau;
      c.lidar_pos_drift = o.map_sigma;
    }
    c.odometry_heading_walk = o.heading_walk;
    c.odometry_position_walk = o.position_walk;
    c.fix_time_offset = 0.0025;  // fixes stamped half-way between IMU samples
    apply_vo_options(o, c);
    const synthetic::Scenario sc = synthetic::make_scenario(c);
    NavigatorConfig nc = synthetic::matching_config(c, m.mode);
    if (o.metric_velocity)
      nc.visual.scale_constant_sigma = nc.visual.scale_markov_sigma = 1e-4;  // nothing left to learn
    nc.use_lidar = m.lidar;
    nc.use_visual = m.visual;
    nc.main.split_local_states = m.split_local;
    nc.lidar.degenerate_handling = m.degeneracy;
    if (o.lidar_velocity_sigma > 0.0) nc.lidar.velocity_noise = o.lidar_velocity_sigma;
    nc.record_history = false;
    FederatedNavigator nav(nc, sc.initial);
    std::vector<double> err, in_window;
    err.reserve(sc.imu.size());
    std::size_t li = 0, vi = 0;
    using clock = std::chrono::steady_clock;
    double t_imu = 0.0, t_fix = 0.0;
    for (std::size_t k = 0; k < sc.imu.size(); ++k) {
      const auto a = clock::now();
      nav.add_imu(sc.imu[k]);
      const auto b = clock::now();
      const double t = sc.imu[k].time;
      while (li < sc.lidar.size() && sc.lidar[li].time <= t + 1e-9) nav.add_lidar(sc.lidar[li++]);
      while (vi < sc.visual.size() && sc.visual[vi].time <= t + 1e-9) nav.add_visual(sc.visual[vi++]);
      const auto e = clock::now();
      t_imu += std::chrono::duration<double>(b - a).count();
      t_fix += std::chrono::duration<double>(e - b).count();
      err.push_back((nav.state().T_world_body.translation() - sc.truth[k].T_world_body.translation()).head<2>().norm());
      if (fault.camera.contains(t) || fault.lidar.contains(t)) in_window.push_back(err.back());
    }
    if (timing) {
      timing->imu_seconds += t_imu;
      timing->fix_seconds += t_fix;
      timing->data_seconds += duration;
      timing->imu += sc.imu.size();
      timing->fixes += sc.lidar.size() + sc.visual.size();
    }
    means.push_back(synthetic::mean(err));
    p95s.push_back(fednav::percentile(err, 0.95));
    window_means.push_back(synthetic::mean(in_window));
  }
  return {fednav::median(means), fednav::median(p95s), fednav::median(window_means)};
}

std::vector<Fault> faults(double duration) {
  return {
      {"no fault", {}, {}},
      {"camera blackout 20 s", {0.35 * duration, 20.0}, {}},
      {"LiDAR degeneracy 10 s", {}, {0.6 * duration, 10.0}},
  };
}

// The methods of the mode table: LiDAR-only and VO-only, then the modes whose name holds `only`
// (all when empty), the centralised EKF always last.
std::vector<Method> mode_methods(const std::string& only) {
  std::vector<Method> methods = {
      {"lidar-only (INS+SF1)", MainFilterMode::kClassic, true, false},
      {"vo-only (INS+SF2)", MainFilterMode::kClassic, false, true},
      {"hybrid", MainFilterMode::kHybrid},
      {"hybrid, degen. drop", MainFilterMode::kHybrid, true, true, true, DegeneracyHandling::kDrop},
      {"paper-wls (printed)", MainFilterMode::kPaperWls},
      {"paper-wls keep-local", MainFilterMode::kPaperWls, true, true, false},
      {"classic (reset)", MainFilterMode::kClassic},
      {"classic keep-local", MainFilterMode::kClassic, true, true, false},
      {"classic-no-reset", MainFilterMode::kClassicNoReset},
      {"adaptive", MainFilterMode::kAdaptive},
      {"centralized EKF", MainFilterMode::kCentralized},
  };
  if (only.empty()) return methods;
  std::vector<Method> kept(methods.begin(), methods.begin() + 2);
  for (std::size_t i = 2; i < methods.size(); ++i) {
    if (methods[i].name.find(only) != std::string::npos || i + 1 == methods.size()) kept.push_back(methods[i]);
  }
  return kept;
}

void print_mode_header(int seeds, double duration, const Options& o) {
  synthetic::Config vo;  // the VO as the runs make it
  apply_vo_options(o, vo);
  std::printf(
      "fusion benchmark: %d seeds (from %d) x %.0f s, 200 Hz IMU (MPU-9250 class), LiDAR odometry 10 Hz (heading walk\n"
      "%g rad/sqrt(m), position walk %g m/sqrt(m), white 2 cm / 5 cm/s / 5 mrad), VO ~28.6 Hz (scale %+g %%,\n"
      "Markov sigma %g, %g m/s%s), fixes stamped 2.5 ms before their IMU sample; horizontal error, medians over seeds\n"
      "of the per-run mean / p95 [m]; paper-wls keeps the paper's time-driven LiDAR model, the others the\n"
      "odometry's distance-driven one\n\n",
      seeds, o.first_seed, duration, o.heading_walk, o.position_walk, 100.0 * vo.scale_constant, vo.scale_markov,
      vo.visual_noise, o.metric_velocity ? ", metric: scale known to the filters" : "");
  if (o.map_lidar) {
    std::printf(
        "--map-lidar: the LiDAR is not the odometry above but a map-based localisation, Gauss-Markov error of\n"
        "tau %g s and sigma %g m, white noise on top, every mode told so\n\n",
        o.map_tau, o.map_sigma);
  }
}

// One path's table: every method with and without faults, then each mode's ratios to the targets.
void path_table(synthetic::Path path, const std::vector<Method>& methods, int seeds, double duration,
                const Options& o) {
  std::printf("%s path\n", path == synthetic::Path::kZigzag ? "zigzag" : "circle");
  std::printf("%-22s", "method");
  for (const Fault& f : faults(duration)) std::printf(" | %-22s", f.name.c_str());
  std::printf("\n");
  std::vector<std::vector<Figures>> table;
  for (const Method& m : methods) {
    std::vector<Figures> row;
    std::printf("%-22s", m.name.c_str());
    for (const Fault& f : faults(duration)) {
      row.push_back(run(m, path, f, seeds, duration, o, nullptr));
      std::printf(" | %8.3f / %-11.3f", row.back().mean, row.back().p95);
    }
    std::printf("\n");
    table.push_back(row);
  }
  const double lidar_only = table[0][0].mean, central = table.back()[0].mean;
  std::printf(
      "targets (no fault): hybrid/lidar-only <= 0.5, hybrid/centralized <= 1.10, fault increase < 10 %%;\n"
      "  [in-window]: mean error inside the blackout / degeneracy window (lidar-only: %.3f / %.3f m)\n",
      table[0][1].window_mean, table[0][2].window_mean);
  for (std::size_t i = 2; i < methods.size(); ++i) {
    std::printf(
        "  %-20s vs lidar-only %.2f, vs centralized %.2f, blackout %+.1f %% [%.3f], degeneracy %+.1f %% [%.3f]\n",
        methods[i].name.c_str(), table[i][0].mean / lidar_only, table[i][0].mean / central,
        100.0 * (table[i][1].mean / table[i][0].mean - 1.0), table[i][1].window_mean,
        100.0 * (table[i][2].mean / table[i][0].mean - 1.0), table[i][2].window_mean);
  }
  std::printf("\n");
}

// The fusion's cost per IMU sample, per fix and per second of data (zigzag, no fault).
void cost_table(const std::vector<Method>& chosen, int seeds, double duration, const Options& o) {
  std::printf("cost (zigzag, no fault, %d seeds):\n", seeds);
  for (const Method& m : chosen) {
    Timing t;
    (void)run(m, synthetic::Path::kZigzag, faults(duration)[0], seeds, duration, o, &t);
    std::printf(
        "  %-20s %.2f us per IMU sample, %.1f us per fix (update + fusion + feedback), "
        "%.2f ms per second of data = %.2f %% of real time\n",
        m.name.c_str(), 1e6 * t.imu_seconds / t.imu, 1e6 * t.fix_seconds / t.fixes,
        1e3 * (t.imu_seconds + t.fix_seconds) / t.data_seconds,
        100.0 * (t.imu_seconds + t.fix_seconds) / t.data_seconds);
  }
}

// Every main-filter mode with and without faults, the targets' ratios, and the fusion's cost.
void mode_table(int seeds, double duration, const std::string& only, const Options& o) {
  const std::vector<Method> methods = mode_methods(only);
  print_mode_header(seeds, duration, o);
  for (synthetic::Path path : {synthetic::Path::kZigzag, synthetic::Path::kCircle})
    path_table(path, methods, seeds, duration, o);
  if (only.empty()) cost_table({methods[2], methods[6], methods.back()}, seeds, duration, o);
}

// What a camera blackout costs when the VO gives the fused error a ratio ρ to the LiDAR-only one
// and both errors are random walks (relative sensors: odometry and VO): variances
// r t and r t / ρ²; inside the blackout the fused variance grows at the LiDAR-only rate, and what
// it gains there stays, since no sensor left after it sees that stretch again. Returns the relative
// increase of the run's mean error (mean of √variance over [0, T]).
double random_walk_blackout_cost(double rho, double duration, const synthetic::Window& blackout) {
  const int n = 20000;
  const double rate_ratio = 1.0 / (rho * rho);
  double with = 0.0, without = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) * duration / n;
    const double in_blackout = std::clamp(t - blackout.start, 0.0, blackout.duration);
    with += std::sqrt(t + (rate_ratio - 1.0) * in_blackout);
    without += std::sqrt(t);
  }
  return with / without - 1.0;
}

// The blackout's cost if the fused error relaxed to the LiDAR-only error and back with one time
// constant: the extra error integrated over time is then the gap times the blackout's length
// whatever the time constant, a fraction (D / T)(1/ρ − 1) of the run's mean (when the run outlasts
// the recovery). An estimate, not a bound: the exact linear-Gaussian check (bench_fusion_targets)
// finds configurations on either side of it.
double first_order_blackout_cost(double rho, double duration, const synthetic::Window& blackout) {
  return blackout.duration / duration * (1.0 / rho - 1.0);
}

// One row of the trade-off: LiDAR-only, hybrid and centralised means without a fault, the
// ratio and blackout cost of the hybrid and of the centralised EKF ("both" when a filter meets the
// two targets), and the two models' costs at the centralised ratio.
void trade_off_row(synthetic::Path path, int seeds, double duration, const Options& o) {
  const std::vector<Method> methods = {{"lidar-only", MainFilterMode::kClassic, true, false},
                                       {"hybrid", MainFilterMode::kHybrid},
                                       {"centralized", MainFilterMode::kCentralized}};
  const std::vector<Fault> f = faults(duration);
  double clean[3], blackout[3];
  for (int k = 0; k < 3; ++k) {
    clean[k] = run(methods[k], path, f[0], seeds, duration, o, nullptr).mean;
    blackout[k] = run(methods[k], path, f[1], seeds, duration, o, nullptr).mean;
  }
  const auto both = [&](int k) { return std::pair{clean[k] / clean[0], blackout[k] / clean[k] - 1.0}; };
  const auto [hr, hc] = both(1);
  const auto [cr, cc] = both(2);
  std::printf("%6.3f %6.3f %6.3f | %5.2f / %+6.1f %% %-4s | %5.2f / %+6.1f %% %-4s | %+6.1f %% %+6.1f %%\n", clean[0],
              clean[1], clean[2], hr, 100.0 * hc, hr <= 0.5 && hc < 0.1 ? "both" : "", cr, 100.0 * cc,
              cr <= 0.5 && cc < 0.1 ? "both" : "", 100.0 * random_walk_blackout_cost(cr, duration, f[1].camera),
              100.0 * first_order_blackout_cost(cr, duration, f[1].camera));
}

// The two targets "hybrid ≤ 0.5 × LiDAR-only" and "a 20 s camera blackout costs < 10 %" against
// each other, the VO made better step by step, with three LiDARs: the scenario's odometry with its
// velocity rows used; the same with them unused (σ 10 m/s: a pose-differencing odometry such as
// ours, whose velocity says nothing its positions do not); and a map-based localisation of bounded
// error (--map-lidar's model, τ 5 s, σ 0.1 m unless given); a row each (trade_off_row).
void trade_off(int seeds, double duration, const Options& base) {
  struct Variant {
    const char* name;
    double vo_noise;  // < 0: the scenario's
    bool metric;
  };
  const std::vector<Variant> variants = {{"scenario VO (5 cm/s, scale +10 %)", -1.0, false},
                                         {"metric VO 5 cm/s", -1.0, true},
                                         {"metric VO 2 cm/s", 0.02, true},
                                         {"metric VO 1 cm/s", 0.01, true},
                                         {"metric VO 0.5 cm/s", 0.005, true}};
  enum class Lidar { kOdometry, kOdometryPositionsOnly, kMap };
  const std::vector<std::pair<Lidar, const char*>> lidars = {
      {Lidar::kOdometry, "odom."}, {Lidar::kOdometryPositionsOnly, "odom. p"}, {Lidar::kMap, "map"}};
  std::printf(
      "trade-off: %d seeds (from %d) x %.0f s; mean horizontal error [m], medians over seeds; ratio = vs "
      "lidar-only (target <= 0.5),\nblackout = the 20 s camera blackout's increase (target < 10 %%). LiDAR: "
      "odom. = the scenario's odometry, odom. p = its velocity\nrows unused, map = bounded error (tau %g s, "
      "sigma %g m). Models at the centralised ratio: walk = both errors random walks,\n1st = first-order "
      "relaxation (D/T)(1/ratio - 1)\n\n",
      seeds, base.first_seed, duration, base.map_tau, base.map_sigma);
  for (synthetic::Path path : {synthetic::Path::kZigzag, synthetic::Path::kCircle}) {
    std::printf("%s path\n%-34s %-7s | %-6s %-6s %-6s | %-21s | %-21s | %-8s %s\n",
                path == synthetic::Path::kZigzag ? "zigzag" : "circle", "VO", "LiDAR", "lidar", "hybrid", "centr.",
                "hybrid ratio/blackout", "centr. ratio/blackout", "walk", "1st");
    for (const auto& [lidar, lidar_name] : lidars) {
      for (const Variant& v : variants) {
        Options o = base;
        o.vo_noise = v.vo_noise;
        o.metric_velocity = v.metric;
        if (lidar == Lidar::kOdometryPositionsOnly) o.lidar_velocity_sigma = 10.0;
        o.map_lidar = lidar == Lidar::kMap;
        std::printf("%-34s %-7s | ", v.name, lidar_name);
        trade_off_row(path, seeds, duration, o);
      }
    }
    std::printf("\n");
  }
}

// "A,B" into two numbers; false when it is not two numbers.
bool parse_pair(const std::string& text, double& a, double& b) {
  return std::sscanf(text.c_str(), "%lf,%lf", &a, &b) == 2;
}

// The --vo-scale-error and --map-lidar values into the options; a message and false when one is bad.
bool apply_pairs(const std::string& scale_error, const std::string& map_lidar, Options& o) {
  if (!scale_error.empty()) {
    o.vo_scale_given = parse_pair(scale_error, o.vo_scale_constant, o.vo_scale_markov) &&
                       std::abs(o.vo_scale_constant) < 1.0 && o.vo_scale_markov >= 0.0 && o.vo_scale_markov < 1.0;
    if (!o.vo_scale_given) {
      std::fprintf(stderr, "--vo-scale-error wants C,M with |C| < 1, 0 ≤ M < 1 (e.g. 0.1,0.02), got %s\n",
                   scale_error.c_str());
      return false;
    }
  }
  if (!map_lidar.empty()) {
    o.map_lidar = parse_pair(map_lidar, o.map_tau, o.map_sigma) && o.map_tau > 0.0 && o.map_sigma > 0.0 &&
                  std::isfinite(o.map_tau) && std::isfinite(o.map_sigma);
    if (!o.map_lidar) {
      std::fprintf(stderr, "--map-lidar wants TAU,SIGMA (s, m; both > 0, e.g. 5,0.1), got %s\n", map_lidar.c_str());
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  int seeds = 5;
  double duration = 120.0;
  std::string only, scale_error, map_lidar;
  bool trade = false;
  CLI::App app{"The main-filter modes on the synthetic zigzag and circle paths of the fusion tests"};
  app.add_option("--seeds", seeds, "runs per figure (seeds from --first-seed)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--duration", duration, "seconds per run")->capture_default_str();
  app.add_option("--only", only, "only the modes whose name holds this (beside LiDAR-only, VO-only, centralised)");
  app.add_option("--first-seed", o.first_seed, "first seed")->capture_default_str();
  app.add_option("--heading-walk", o.heading_walk, "the odometry's heading walk, rad/sqrt(m)")->capture_default_str();
  app.add_option("--position-walk", o.position_walk, "the odometry's position walk, m/sqrt(m)")->capture_default_str();
  app.add_option("--lidar-velocity-sigma", o.lidar_velocity_sigma,
                 "the sigma the filters give the odometry's velocity rows, m/s (0: the filters' own)");
  app.add_option("--vo-noise", o.vo_noise, "the VO's white noise, m/s (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--vo-scale-error", scale_error, "C,M: the VO's constant scale error and Markov sigma");
  app.add_flag("--metric-velocity", o.metric_velocity, "the VO as a metric velocity sensor, the filters told so");
  app.add_option("--map-lidar", map_lidar, "TAU,SIGMA: a LiDAR of bounded error (Gauss-Markov, s, m)");
  app.add_flag("--trade-off", trade, "the two targets against each other instead of the mode table");
  CLI11_PARSE(app, argc, argv);
  if (!apply_pairs(scale_error, map_lidar, o)) return 2;
  if (trade) {
    trade_off(seeds, duration, o);
  } else {
    mode_table(seeds, duration, only, o);
  }
  return 0;
}
