// The streaming navigator under sensor faults on the simulated office: for each seed, a clean run
// and runs with each fault, every one simulated anew (cached under --cache) and replayed through
// `fednav run`'s navigator configurations. For each fault it prints, as medians over the seeds and
// with the count of seeds meeting each target:
//   - the largest error while the fault lasts,
//   - the error 5 s after the fault's end against 3x the clean run's error then + 5 cm,
//   - the final error against 2x the clean run's final error + 5 cm,
//   - the mean error against the clean run's (camera blackout: < +10 %),
// and for the clean runs the mean and 95th percentile of each method with the navigator's CPU time
// and real-time factor.
//
//   build/bench/bench_navigator_faults --seeds 10 --first-seed 11 --path zigzag --duration 140
//       --faults lidar-dropout:83:10,camera-blackout:60:20 --methods federated,lidar-ins,lidar,centralized
// (one command line)
#include <fednav/core/error.hpp>
#include <fednav/eval/statistics.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/pipeline/metrics.hpp>
#include <fednav/pipeline/run.hpp>
#include <fednav/sim/simulator.hpp>

#include <CLI/CLI.hpp>

#include "bench_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace fednav;

struct Options {
  int seeds = 10;
  int first_seed = 11;
  std::string path = "zigzag";
  double duration = 140.0;
  std::string faults = "lidar-dropout:83:10";
  std::string methods = "federated,lidar-ins,lidar,centralized";
  std::string cache = bench::default_cache_dir();
};

// The dataset of one seed and fault list, simulated once and kept under the cache folder.
io::Dataset dataset(const Options& o, int seed, const std::string& faults) {
  return io::Dataset::open(bench::simulated_dataset(o.cache, o.path, o.duration, seed, faults));
}

// The horizontal error at time t (the nearest evaluated instant).
double error_at(const std::vector<std::pair<Time, double>>& e, Time t) {
  if (e.empty()) return NAN;
  const auto it = std::lower_bound(e.begin(), e.end(), t, [](const auto& p, Time x) { return p.first < x; });
  return it == e.end() ? e.back().second : it->second;
}

double worst_in(const std::vector<std::pair<Time, double>>& e, Time begin, Time end) {
  double worst = 0.0;
  for (const auto& [t, v] : e)
    if (t >= begin && t < end) worst = std::max(worst, v);
  return worst;
}

double median(const std::vector<double>& v) { return bench::median_or_nan(v); }

struct MethodOutcome {
  std::vector<std::pair<Time, double>> errors;
  double mean = NAN, p95 = NAN, seconds = 0.0, realtime = 0.0;
};

std::map<std::string, MethodOutcome> run_methods(const io::Dataset& data,
                                                 const std::vector<pipeline::Method>& methods) {
  pipeline::RunConfig config;
  config.methods = methods;
  const pipeline::RunResult result = pipeline::run(data, config);
  std::map<std::string, MethodOutcome> out;
  for (const pipeline::MethodRun& m : result.methods) {
    MethodOutcome o;
    if (m.ran && m.metrics) {
      o.errors = pipeline::horizontal_errors(data.groundtruth(), m.trajectory);
      o.mean = m.metrics->horizontal.mean;
      o.p95 = m.metrics->horizontal.p95;
    }
    o.seconds = m.seconds;
    o.realtime = m.realtime_factor;
    out[pipeline::to_string(m.method)] = std::move(o);
  }
  return out;
}

// One row of targets per fault and method: medians over the seeds and the seeds that meet each.
struct FaultRow {
  std::vector<double> in_fault, after5, after5_bound, final_error, final_bound, mean, clean_mean;
};

void print_fault_row(const std::string& fault, const std::string& method, const FaultRow& r, const sim::Fault& f) {
  auto count = [](const std::vector<double>& a, const std::vector<double>& b) {
    int n = 0;
    for (std::size_t i = 0; i < a.size(); ++i) n += a[i] < b[i];
    return n;
  };
  int in_fault_ok = 0, mean_ok = 0;
  for (std::size_t i = 0; i < r.in_fault.size(); ++i) {
    in_fault_ok += r.in_fault[i] < 0.5;
    mean_ok += r.mean[i] < 1.1 * r.clean_mean[i];
  }
  const std::size_t n = r.mean.size();
  std::printf(
      "| %s | %s | %.3f (%d/%zu < 0.5) | %.3f vs %.3f (%d/%zu) | %.3f vs %.3f (%d/%zu) | %.3f vs %.3f (%+.1f %%, "
      "%d/%zu < +10 %%) |\n",
      fault.c_str(), method.c_str(), median(r.in_fault), in_fault_ok, n, median(r.after5), median(r.after5_bound),
      count(r.after5, r.after5_bound), n, median(r.final_error), median(r.final_bound),
      count(r.final_error, r.final_bound), n, median(r.mean), median(r.clean_mean),
      100.0 * (median(r.mean) / median(r.clean_mean) - 1.0), mean_ok, n);
  (void)f;
}

// What the runs give: per fault and method the targets' rows, and the clean runs' figures per method.
struct Results {
  std::map<std::string, std::map<std::string, FaultRow>> rows;
  std::map<std::string, std::vector<double>> clean_mean, clean_p95, clean_rt;
};

// One seed: its clean run and a run with each fault, every method.
void run_seed(const Options& o, int seed, const std::vector<pipeline::Method>& methods,
              const std::vector<std::string>& faults, Results& res) {
  const auto clean = run_methods(dataset(o, seed, ""), methods);
  for (const auto& [name, m] : clean) {
    res.clean_mean[name].push_back(m.mean);
    res.clean_p95[name].push_back(m.p95);
    res.clean_rt[name].push_back(m.realtime);
  }
  for (const std::string& fault : faults) {
    const sim::Fault f = sim::parse_faults(fault).front();
    const Time end = f.start + f.duration;
    for (const auto& [name, m] : run_methods(dataset(o, seed, fault), methods)) {
      const MethodOutcome& c = clean.at(name);
      FaultRow& r = res.rows[fault][name];
      r.in_fault.push_back(worst_in(m.errors, f.start, end));
      r.after5.push_back(error_at(m.errors, end + 5.0));
      r.after5_bound.push_back(3.0 * error_at(c.errors, end + 5.0) + 0.05);
      r.final_error.push_back(m.errors.empty() ? NAN : m.errors.back().second);
      r.final_bound.push_back(2.0 * (c.errors.empty() ? NAN : c.errors.back().second) + 0.05);
      r.mean.push_back(m.mean);
      r.clean_mean.push_back(c.mean);
      std::fprintf(stderr, "seed %d %s %s: worst during %.3f, 5 s after %.3f (bound %.3f), final %.3f (bound %.3f)\n",
                   seed, fault.c_str(), name.c_str(), r.in_fault.back(), r.after5.back(), r.after5_bound.back(),
                   r.final_error.back(), r.final_bound.back());
    }
  }
}

void print_tables(const Options& o, const Results& res) {
  std::printf("\n%s, %.0f s, seeds %d-%d: clean runs (medians)\n\n", o.path.c_str(), o.duration, o.first_seed,
              o.first_seed + o.seeds - 1);
  std::printf("| method | mean [m] | p95 [m] | real-time factor |\n|---|---:|---:|---:|\n");
  for (const auto& [name, v] : res.clean_mean)
    std::printf("| %s | %.3f | %.3f | %.1f |\n", name.c_str(), median(v), median(res.clean_p95.at(name)),
                median(res.clean_rt.at(name)));
  std::printf("\nfaults (medians over seeds; in brackets the seeds that meet the target)\n\n");
  std::printf(
      "| fault | method | worst during | 5 s after vs 3x clean + 5 cm | final vs 2x clean + 5 cm | mean vs clean "
      "|\n");
  std::printf("|---|---|---:|---:|---:|---:|\n");
  for (const auto& [fault, per_method] : res.rows)
    for (const auto& [name, r] : per_method) print_fault_row(fault, name, r, sim::parse_faults(fault).front());
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"The streaming navigator under sensor faults on the simulated office"};
  app.add_option("--seeds", o.seeds, "number of seeds")->capture_default_str();
  app.add_option("--first-seed", o.first_seed, "first seed")->capture_default_str();
  app.add_option("--path", o.path, "built-in path")->capture_default_str();
  app.add_option("--duration", o.duration, "simulated seconds")->capture_default_str();
  app.add_option("--faults", o.faults, "faults, each run alone (kind:start:duration, comma-separated)")
      ->capture_default_str();
  app.add_option("--methods", o.methods, "methods of fednav run")->capture_default_str();
  app.add_option("--cache", o.cache, "folder of the simulated datasets")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const std::vector<pipeline::Method> methods = pipeline::parse_methods(o.methods);
    const std::vector<std::string> faults = bench::split_list(o.faults);
    Results res;
    for (int seed = o.first_seed; seed < o.first_seed + o.seeds; ++seed) {
      run_seed(o, seed, methods, faults, res);
      std::fprintf(stderr, "seed %d done\n", seed);
    }
    print_tables(o, res);
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_navigator_faults: %s\n", e.what());
    return 1;
  }
}
