// libFuzzer target: the KITTI pose-file parser (by frame index, and with a times file taken from the
// first lines of the input). Only fednav::Error may escape; anything else crashes.
#include "fuzz_support.hpp"

#include <fednav/core/error.hpp>
#include <fednav/io/trajectory_io.hpp>

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fednav;
  const std::string text = fuzz::as_text(data, size);
  try {
    const Trajectory t = io::parse_kitti(text, "fuzz_poses.txt");
    for (std::size_t i = 0; i < t.size(); ++i) {
      fuzz::require(t.time(i) == static_cast<double>(i), "frame index is the time");
      fuzz::require(t.pose(i).translation().allFinite(), "finite translation");
    }
  } catch (const Error&) {
  }
  // The same bytes as a times file, then as poses with those times.
  try {
    const std::vector<Time> times = io::parse_times(text, "fuzz_times.txt");
    (void)io::parse_kitti(text, "fuzz_poses.txt", times);
  } catch (const Error&) {
  }
  return 0;
}
