// libFuzzer target: the EuRoC/ASL IMU CSV parser. Only fednav::Error may escape; anything else crashes.
#include "fuzz_support.hpp"

#include <fednav/core/error.hpp>
#include <fednav/io/imu_csv.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fednav;
  try {
    const std::vector<ImuSample> samples = io::parse_imu_csv(fuzz::as_text(data, size), "fuzz_imu.csv");
    for (std::size_t i = 1; i < samples.size(); ++i) {
      fuzz::require(samples[i].time >= samples[i - 1].time, "IMU times do not go back");
    }
  } catch (const Error&) {
  }
  return 0;
}
