#pragma once
// One small simulated dataset (the office zigzag's still start and first metres, a 160x120 camera)
// and `fednav run`'s federated poses on it, made once per test program and shared by the tests that
// compare another way of feeding the navigator with the offline run.
#include "support/test_data.hpp"

#include <fednav/io/dataset.hpp>
#include <fednav/pipeline/run.hpp>
#include <fednav/sim/simulator.hpp>

#include <unistd.h>

#include <string>

namespace fednav::pipeline::test_support {

inline const io::Dataset& small_office() {
  static const io::Dataset dataset = [] {
    sim::SimulationConfig sim;
    sim.duration = 8.5;  // the still start (6.8 s), the alignment's window of motion and a little more
    sim.pictures = false;
    sim.sensors.camera.width = 160, sim.sensors.camera.height = 120;  // a small camera keeps it fast
    sim.sensors.camera.fx = sim.sensors.camera.fy = 115.0;
    sim.sensors.camera.cx = 80.0, sim.sensors.camera.cy = 60.0;
    // One folder per test process: CTest runs the suites that share it in parallel processes.
    const std::string dir = test::scratch_dir("small_office_" + std::to_string(::getpid()));
    (void)sim::simulate(sim, dir);
    return io::Dataset::open(dir);
  }();
  return dataset;
}

inline RunConfig federated_only() {
  RunConfig config;
  config.methods = {Method::kFederated};
  return config;
}

inline const RunResult& small_office_federated_run() {
  static const RunResult result = run(small_office(), federated_only());
  return result;
}

}  // namespace fednav::pipeline::test_support
