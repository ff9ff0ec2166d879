#pragma once
// What the benchmark programs share: where their data comes from (the shared real recordings, a
// cache of simulated datasets under the system's temporary folder) and small helpers.

#include <fednav/core/order_statistics.hpp>
#include <fednav/sim/simulator.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fednav::bench {

// The shared real recordings: ../shared/data relative to the project root (set by CMake,
// FEDNAV_SHARED_DATA_DIR).
inline std::string shared_data_dir() { return FEDNAV_SHARED_DATA_DIR; }

// The default cache of the benchmarks' simulated datasets, shared by all of them:
// <system temp>/fednav-bench.
inline std::string default_cache_dir() { return (std::filesystem::temp_directory_path() / "fednav-bench").string(); }

// The built-in office simulated on `path` for `duration` s (0: the whole path) with `seed` and
// `faults` (sim::parse_faults), once: kept under `cache`. A simulation stopped half-way leaves a
// folder without the completion marker and is simulated again.
inline std::string simulated_dataset(const std::string& cache, const std::string& path, double duration, int seed,
                                     const std::string& faults = "") {
  std::string tag = faults.empty() ? "clean" : faults;
  std::replace(tag.begin(), tag.end(), ':', '_');
  const std::string span = duration > 0.0 ? std::to_string(static_cast<int>(duration)) : "full";
  const std::string dir = cache + "/" + path + "_" + span + "_s" + std::to_string(seed) + "_" + tag;
  const std::string done = dir + "/.complete";
  if (!std::filesystem::exists(done)) {
    std::fprintf(stderr, "simulating %s ...\n", dir.c_str());
    sim::SimulationConfig config;
    config.path = path;
    config.seed = static_cast<std::uint64_t>(seed);
    if (duration > 0.0) config.duration = duration;
    config.pictures = false;
    config.faults = sim::parse_faults(faults);
    std::filesystem::remove_all(dir);
    (void)sim::simulate(config, dir);
    std::ofstream(done) << "simulated\n";
  }
  return dir;
}

// Whether `path` exists; when not, says on stderr that `what` is skipped.
inline bool present_or_skip(const std::string& path, const std::string& what) {
  if (std::filesystem::exists(path)) return true;
  std::fprintf(stderr, "skipped: %s (%s not found)\n", what.c_str(), path.c_str());
  return false;
}

// The items of a comma-separated list (empty items dropped).
inline std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream s(list);
  for (std::string item; std::getline(s, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

// numpy's median of a series the tables print, NaN for an empty one.
inline double median_or_nan(const std::vector<double>& v) { return v.empty() ? NAN : fednav::median(v); }

}  // namespace fednav::bench
