// A simulated dataset and the same dataset written as a ROS 1 bag give identical runs: the same
// poses to the bit for every method that ran.
#include "pipeline/small_office.hpp"
#include "support/test_data.hpp"

#include <fednav/io/dataset.hpp>
#include <fednav/io/rosbag_writer.hpp>
#include <fednav/pipeline/run.hpp>

#include <gtest/gtest.h>

namespace fednav::pipeline {
namespace {

TEST(RosbagRun, BagAndFolderGiveIdenticalRuns) {
  if (!io::rosbag_supported()) GTEST_SKIP() << "fednav was built without ROS 1 bag support";
  const io::Dataset& folder = test_support::small_office();
  const std::string dir = test::scratch_dir("rosbag_run");
  (void)io::write_rosbag(folder, dir + "/sim.bag");
  const io::Dataset bag = io::Dataset::open(dir + "/sim.bag");
  const RunResult& a = test_support::small_office_federated_run();
  const RunResult b = run(bag, test_support::federated_only());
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
