// libFuzzer target: the EuRoC/ASL ground-truth CSV parsers (pose trajectory and NavState ground
// truth). Only fednav::Error may escape; anything else crashes.
#include "fuzz_support.hpp"

#include <fednav/core/error.hpp>
#include <fednav/io/groundtruth_csv.hpp>
#include <fednav/io/trajectory_io.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fednav;
  const std::string text = fuzz::as_text(data, size);
  try {
    const Trajectory t = io::parse_euroc_csv(text, "fuzz_gt.csv");
    fuzz::require(!t.empty(), "a parsed trajectory has poses");
  } catch (const Error&) {
  }
  try {
    const std::vector<NavState> states = io::parse_groundtruth_csv(text, "fuzz_gt.csv");
    for (std::size_t i = 1; i < states.size(); ++i) {
      fuzz::require(states[i].time > states[i - 1].time, "ground-truth times strictly increase");
    }
  } catch (const Error&) {
  }
  return 0;
}
