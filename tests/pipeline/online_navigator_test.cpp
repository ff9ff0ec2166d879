// The online navigator fed as a robot's drivers deliver (scans at the end of their sweep, an image
// arriving before the IMU sample of the same stamp, a shorter latency limit) gives the same poses
// as `fednav run` on the recording: the node and the offline replay agree.
#include "pipeline/small_office.hpp"
#include "support/test_data.hpp"

#include <fednav/core/euler.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/pipeline/initial_state.hpp>
#include <fednav/pipeline/online_navigator.hpp>
#include <fednav/pipeline/run.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace fednav::pipeline {
namespace {

using Measurement = std::variant<ImuSample, LidarScan, CameraFrame>;

// The order a node sees: a scan when its sweep ends, an image 0.1 ms before the IMU sample of its
// stamp (another connection), each stream in order.
std::vector<Measurement> arrivals(const io::Dataset& d) {
  std::vector<double> at;
  std::vector<Measurement> in;
  io::DatasetStream stream = d.stream();
  while (auto m = stream.next()) {
    double t = std::visit([](const auto& x) { return x.time; }, *m);
    if (const auto* scan = std::get_if<LidarScan>(&*m)) {
      float last = 0.0f;
      for (const LidarPoint& p : scan->points) last = std::max(last, p.time_offset);
      t += last + 0.002;
    } else if (std::holds_alternative<CameraFrame>(*m)) {
      t -= 1e-4;
    }
    at.push_back(t);
    in.push_back(std::move(*m));
  }
  std::vector<std::size_t> order(in.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&at](std::size_t a, std::size_t b) { return at[a] < at[b]; });
  std::vector<Measurement> ordered;
  for (std::size_t i : order) ordered.push_back(std::move(in[i]));
  return ordered;
}

// Run with each release rule: after max_latency, and as soon as every sensor's stream has passed a
// measurement (sensors_in_order); the order, and so every pose, is the same.
class OnlineNavigatorRelease : public ::testing::TestWithParam<bool> {};

TEST_P(OnlineNavigatorRelease, GivesTheSamePosesAsTheOfflineRun) {
  const io::Dataset& d = test_support::small_office();
  const RunConfig run_config = test_support::federated_only();
  const RunResult& offline = test_support::small_office_federated_run();
  ASSERT_TRUE(offline.methods[0].ran) << offline.methods[0].note;
  const Trajectory& expected = offline.methods[0].trajectory;

  // The node's settings: the same method, the sensors' figures, the known start pose.
  OnlineNavigatorConfig config;
  std::string why;
  RunConfig with_imu = run_config;
  apply_imu_info(*d.sensors().imu, with_imu.navigator.filter);
  config.navigator = *method_config(Method::kFederated, with_imu, true, true, true, why);
  config.navigator.max_latency = 0.06;  // shorter than fednav run's: changes when, not what
  config.navigator.sensors_in_order = GetParam();
  config.still.gravity = d.sensors().imu->gravity;
  const InitialState init = initial_state(d);
  OnlineNavigator online(config, sensor_rig(d));
  for (const NavState& gt : d.groundtruth()) online.add_start_reference(gt);  // the known start
  Trajectory got;
  online.set_output([&got](const NavigatorOutput& out) {
    // fednav run's recording rule at 20 Hz
    if (!got.empty() && out.time - got.times().back() < 1.0 / 20.0 - 1e-9) return;
    if (!got.empty() && !(out.time > got.times().back())) return;
    got.push_back(out.time, out.state.T_world_body);
  });
  std::size_t refused = 0;
  online.set_refusal([&refused](Sensor, const AddResult&) { ++refused; });
  EXPECT_EQ(online.phase(), OnlinePhase::kWaitingForStill);
  for (Measurement& m : arrivals(d)) {
    const AddResult r = std::visit([&online](auto& x) { return online.add(std::move(x)); }, m);
    ASSERT_TRUE(r.accepted()) << r.message;
  }
  online.flush();
  ASSERT_EQ(online.phase(), OnlinePhase::kRunning) << online.status();
  EXPECT_EQ(online.start()->time, init.state.time);
  EXPECT_EQ(refused, 0U);

  ASSERT_GT(expected.size(), 20U);
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(got.time(i), expected.time(i)) << i;
    ASSERT_EQ(got.pose(i).translation(), expected.pose(i).translation()) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Rules, OnlineNavigatorRelease, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& p) { return p.param ? "InOrder" : "Latency"; });

TEST(OnlineNavigator, WaitsWhileTheRobotNeverStandsStill) {
  OnlineNavigatorConfig config;
  config.navigator.use_lidar = config.navigator.use_camera = false;
  OnlineNavigator online(config, SensorRig{});
  for (int k = 0; k < 2000; ++k) {  // 10 s of turning
    const double t = 0.005 * k;
    ASSERT_TRUE(
        online.add(ImuSample{t, Eigen::Vector3d(0.0, 0.0, 0.5 + 0.3 * std::sin(t)), Eigen::Vector3d(0, 0, 9.81)})
            .accepted());
  }
  EXPECT_EQ(online.phase(), OnlinePhase::kWaitingForStill);
  EXPECT_NE(online.status().find("waiting for a still start"), std::string::npos);
  EXPECT_EQ(online.add(LidarScan{}).outcome, AddOutcome::kUnusedSensor);
  EXPECT_EQ(online.add(ImuSample{std::nan(""), {}, {}}).outcome, AddOutcome::kBadData);
}

}  // namespace
}  // namespace fednav::pipeline
