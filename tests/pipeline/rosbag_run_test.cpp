// A simulated dataset and the same dataset written as a ROS 1 bag give identical runs: the same
// poses to the bit for every method that ran.
#include "support/test_data.hpp"

#include <fednav/io/dataset.hpp>
#include <fednav/io/rosbag_writer.hpp>
#include <fednav/pipeline/run.hpp>
#include <fednav/sim/simulator.hpp>

#include <gtest/gtest.h>

namespace fednav::pipeline {
namespace {

TEST(RosbagRun, BagAndFolderGiveIdenticalRuns) {
  if (!io::rosbag_supported()) GTEST_SKIP() << "fednav was built without ROS 1 bag support";
  sim::SimulationConfig sim;
  sim.duration = 7.5;  // the still start (6.8 s) and the first metres
  sim.pictures = false;
  sim.sensors.camera.width = 160, sim.sensors.camera.height = 120;  // a small camera keeps it fast
  sim.sensors.camera.fx = sim.sensors.camera.fy = 115.0;
  sim.sensors.camera.cx = 80.0, sim.sensors.camera.cy = 60.0;
  const std::string dir = test::scratch_dir("rosbag_run");
  (void)sim::simulate(sim, dir + "/folder");
  const io::Dataset folder = io::Dataset::open(dir + "/folder");
  (void)io::write_rosbag(folder, dir + "/sim.bag");
  const io::Dataset bag = io::Dataset::open(dir + "/sim.bag");

  RunConfig config;
  config.methods = {Method::kFederated};
  const RunResult a = run(folder, config);
  const RunResult b = run(bag, config);
  ASSERT_EQ(a.methods.size(), b.methods.size());
  for (std::size_t m = 0; m < a.methods.size(); ++m) {
    SCOPED_TRACE(to_string(a.methods[m].method));
    ASSERT_TRUE(a.methods[m].ran) << a.methods[m].note;
    const Trajectory& x = a.methods[m].trajectory;
    const Trajectory& y = b.methods[m].trajectory;
    ASSERT_GT(x.size(), 10U);
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      ASSERT_EQ(x.time(i), y.time(i)) << i;
      ASSERT_EQ(x.pose(i).translation(), y.pose(i).translation()) << i;
      ASSERT_EQ(x.pose(i).rotation().quaternion().coeffs(), y.pose(i).rotation().quaternion().coeffs()) << i;
    }
  }
}

}  // namespace
}  // namespace fednav::pipeline
