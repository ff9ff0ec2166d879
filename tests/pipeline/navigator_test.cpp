// The streaming navigator: its reorder buffer, what it refuses, that it needs no look-ahead, and
// that it carries the INS through a LiDAR dropout and re-localises the odometry afterwards.
#include "support/test_data.hpp"

#include "pipeline/measurement_buffer.hpp"

#include <fednav/core/error.hpp>
#include <fednav/io/dataset.hpp>
#include <fednav/pipeline/initial_state.hpp>
#include <fednav/pipeline/navigator.hpp>
#include <fednav/pipeline/run.hpp>
#include <fednav/sim/simulator.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <variant>

namespace fednav::pipeline {
namespace {

ImuSample still_sample(Time t) {
  ImuSample s;
  s.time = t;
  s.specific_force = Eigen::Vector3d(0.0, 0.0, 9.80665);
  return s;
}

TEST(MeasurementBuffer, ReleasesInTimeOrderAfterTheLatencyAndRefusesTheOld) {
  MeasurementBuffer buffer(0.1);
  for (Time t : {0.00, 0.03, 0.01, 0.02}) buffer.push(t, still_sample(t));
  EXPECT_FALSE(buffer.pop().has_value()) << "nothing is 0.1 s older than the newest (0.03 s) yet";
  buffer.push(0.125, still_sample(0.125));
  std::vector<Time> out;
  while (auto b = buffer.pop()) out.push_back(b->key);
  EXPECT_EQ(out, (std::vector<Time>{0.00, 0.01, 0.02}));
  EXPECT_FALSE(buffer.accepts(0.015)) << "older than what was released";
  EXPECT_TRUE(buffer.accepts(0.02));
  while (auto b = buffer.pop(true)) out.push_back(b->key);
  EXPECT_EQ(out.back(), 0.125);
}

TEST(MeasurementBuffer, ReleasesOnceEveryExpectedStreamHasPassed) {
  MeasurementBuffer buffer(0.1, {true, true, false});  // streams 0 and 1 in order; 2 not waited for
  const auto released = [&buffer] {
    std::vector<Time> out;
    while (auto b = buffer.pop()) out.push_back(b->key);
    return out;
  };
  buffer.push(0.00, still_sample(0.00), 0);
  buffer.push(0.01, still_sample(0.01), 0);
  EXPECT_TRUE(released().empty()) << "stream 1 has sent nothing: the latency rule holds";
  buffer.push(0.005, still_sample(0.005), 1);
  EXPECT_EQ(released(), (std::vector<Time>{0.00, 0.005})) << "both streams are past 0.005, not past 0.01";
  buffer.push(0.02, still_sample(0.02), 2);
  EXPECT_TRUE(released().empty()) << "a stream not expected moves nothing";
  buffer.push(0.03, still_sample(0.03), 1);
  EXPECT_EQ(released(), (std::vector<Time>{0.01}));
  buffer.push(0.15, still_sample(0.15), 1);  // stream 0 silent: 0.1 s after the newest, all goes
  EXPECT_EQ(released(), (std::vector<Time>{0.02, 0.03}));
  buffer.push(0.16, still_sample(0.16), 0);
  EXPECT_EQ(released(), (std::vector<Time>{0.15}));
  buffer.push(0.17, still_sample(0.17), 1, 0.30);  // a scan keyed at mid-sweep, its sweep ending at 0.30
  EXPECT_EQ(released(), (std::vector<Time>{0.16}));
  buffer.push(0.29, still_sample(0.29), 0);
  EXPECT_EQ(released(), (std::vector<Time>{0.17, 0.29})) << "stream 1 has passed 0.30";
}

// An IMU-only navigator standing still: outputs at every sample, in order, each only from the data
// up to its time; late, unused and malformed data refused with the sensor named.
TEST(Navigator, StreamsAnImuOnlyStateAndRefusesWhatItCannotUse) {
  NavigatorConfig config;
  config.use_lidar = config.use_camera = false;
  config.max_latency = 0.02;
  NavigatorStart start;
  start.state.time = 0.0;
  Navigator nav(config, SensorRig{}, start);
  std::vector<Time> output_times;
  Time newest_added = 0.0;
  nav.set_output([&](const NavigatorOutput& out) {
    output_times.push_back(out.time);
    EXPECT_LE(out.time, newest_added) << "an output before its data arrived";
    EXPECT_EQ(out.health[index(Sensor::kImu)].state, SensorState::kHealthy);
    EXPECT_EQ(out.health[index(Sensor::kLidar)].state, SensorState::kUnused);
  });
  // 200 Hz, each pair of samples swapped: within the latency, so every sample is used in order.
  for (int i = 1; i <= 400; i += 2) {
    for (int k : {i + 1, i}) {
      newest_added = std::max(newest_added, k * 0.005);
      EXPECT_TRUE(nav.add(still_sample(k * 0.005)).accepted());
    }
  }
  nav.flush();
  ASSERT_EQ(output_times.size(), 400u);
  for (std::size_t i = 1; i < output_times.size(); ++i) ASSERT_GT(output_times[i], output_times[i - 1]);
  // Standing still on a perfect IMU: the INS stays put.
  EXPECT_LT(nav.latest().state.T_world_body.translation().norm(), 1e-9);

  const AddResult late = nav.add(still_sample(1.0));
  EXPECT_EQ(late.outcome, AddOutcome::kTooLate);
  EXPECT_NE(late.message.find("imu"), std::string::npos) << late.message;
  LidarScan scan;
  scan.time = 2.1;
  const AddResult unused = nav.add(scan);
  EXPECT_EQ(unused.outcome, AddOutcome::kUnusedSensor);
  EXPECT_NE(unused.message.find("lidar"), std::string::npos) << unused.message;
  EXPECT_EQ(nav.add(still_sample(std::numeric_limits<double>::quiet_NaN())).outcome, AddOutcome::kBadData);
  EXPECT_EQ(nav.health(Sensor::kImu).refused, 2u);
}

TEST(Navigator, RefusesAnInconsistentConfiguration) {
  NavigatorConfig config;
  config.use_imu = false;  // a fused pose needs the IMU
  EXPECT_THROW(Navigator(config, SensorRig{}, NavigatorStart{}), fednav::Error);
  config = NavigatorConfig{};
  config.use_camera = false;  // a LiDAR without its mounting
  EXPECT_THROW(Navigator(config, SensorRig{}, NavigatorStart{}), fednav::Error);
}

// The office zigzag's first 40 s with IMU and LiDAR, the LiDAR silent for 5 s in the middle of
// the motion: INS/LiDAR bridges the gap on the INS, the odometry re-localises from the fused
// prediction when the scans come back, and the error returns to the clean run's level.
struct DropoutRun {
  double clean_mean = 0.0;
  double worst_in_gap = 0.0;
  double worst_after_recovery = 0.0;  // from 3 s after the gap to the end
  double clean_worst_after = 0.0;     // the clean run over the same span
  std::size_t relocalised = 0;
  bool silent_seen = false;
};

io::Dataset simulate_zigzag(const std::string& name, double seconds, const std::string& faults) {
  sim::SimulationConfig config;
  config.duration = seconds;
  config.pictures = false;
  config.sensors.use_camera = false;
  config.faults = sim::parse_faults(faults);
  const std::string dir = test::scratch_dir("navigator_" + name);
  (void)sim::simulate(config, dir);
  return io::Dataset::open(dir);
}

// Horizontal error of a trajectory against the truth, per trajectory time.
std::map<Time, double> errors(const io::Dataset& data, const Trajectory& t) {
  std::map<Time, double> out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto gt = groundtruth_at(data, t.time(i));
    if (gt) out[t.time(i)] = (t.pose(i).translation() - gt->T_world_body.translation()).head<2>().norm();
  }
  return out;
}

// A navigator of the "lidar-ins" method replayed over a dataset by hand, its health recorded.
struct Replay {
  Trajectory trajectory;
  std::vector<std::pair<Time, SensorState>> lidar_health;
  bool finite = true;
};

Replay replay(const io::Dataset& data) {
  RunConfig run_config;
  std::string why;
  const NavigatorConfig config = *method_config(Method::kLidarIns, run_config, true, true, false, why);
  const InitialState init = initial_state(data);
  Navigator nav(config, sensor_rig(data), {init.state});
  Replay r;
  nav.set_output([&r](const NavigatorOutput& out) {
    r.finite = r.finite && out.state.T_world_body.translation().allFinite();
    if (r.trajectory.empty() || out.time >= r.trajectory.times().back() + 0.05) {
      r.trajectory.push_back(out.time, out.state.T_world_body);
      r.lidar_health.emplace_back(out.time, out.health[index(Sensor::kLidar)].state);
    }
  });
  io::DatasetStream stream = data.stream();
  while (auto m = stream.next()) {
    if (const auto* imu = std::get_if<ImuSample>(&*m)) {
      if (imu->time > init.state.time) (void)nav.add(*imu);
    } else if (auto* scan = std::get_if<LidarScan>(&*m)) {
      (void)nav.add(std::move(*scan));
    }
  }
  nav.flush();
  return r;
}

TEST(Navigator, ReportsASilentLidarAndBridgesAnImuGap) {
  const io::Dataset data = simulate_zigzag("faults", 32.0, "lidar-dropout:15:3,imu-gap:24:0.5");
  const io::Dataset clean = simulate_zigzag("clean_short", 32.0, "");
  const Replay r = replay(data);
  const Replay c = replay(clean);
  EXPECT_TRUE(r.finite);
  std::size_t silent = 0, healthy_after = 0;
  for (const auto& [t, state] : r.lidar_health) {
    if (t > 16.0 && t < 18.0) silent += state == SensorState::kSilent;
    if (t > 19.0 && t < 23.0) healthy_after += state == SensorState::kHealthy;
  }
  EXPECT_GT(silent, 30u) << "the LiDAR is silent from 15 s to 18 s";
  EXPECT_GT(healthy_after, 70u) << "and healthy again once its scans are back";
  // Within 5 s of the IMU gap's end the error is back to the clean run's level.
  const auto e_fault = errors(data, r.trajectory);
  const auto e_clean = errors(clean, c.trajectory);
  double worst = 0.0, clean_worst = 0.0;
  for (const auto& [t, e] : e_fault)
    if (t > 29.5) worst = std::max(worst, e);
  for (const auto& [t, e] : e_clean)
    if (t > 29.5) clean_worst = std::max(clean_worst, e);
  EXPECT_LT(worst, 2.0 * clean_worst + 0.02) << "clean " << clean_worst;
}

TEST(Navigator, BridgesALidarDropoutAndRelocalisesAfterIt) {
  constexpr double kGapStart = 20.0, kGap = 5.0;
  const io::Dataset clean = simulate_zigzag("clean", 40.0, "");
  const io::Dataset faulty = simulate_zigzag("dropout", 40.0, "lidar-dropout:20:5");
  RunConfig config;
  config.methods = {Method::kLidarIns};
  const RunResult a = run(clean, config);
  const RunResult b = run(faulty, config);
  ASSERT_TRUE(a.methods[0].ran && b.methods[0].ran) << b.methods[0].note;
  const auto e_clean = errors(clean, a.methods[0].trajectory);
  const auto e_fault = errors(faulty, b.methods[0].trajectory);
  DropoutRun r;
  for (const auto& [t, e] : e_fault) {
    if (t >= kGapStart && t < kGapStart + kGap) r.worst_in_gap = std::max(r.worst_in_gap, e);
    if (t >= kGapStart + kGap + 3.0) r.worst_after_recovery = std::max(r.worst_after_recovery, e);
  }
  for (const auto& [t, e] : e_clean)
    if (t >= kGapStart + kGap + 3.0) r.clean_worst_after = std::max(r.clean_worst_after, e);
  r.relocalised = b.methods[0].stats.lidar_relocalisations;
  EXPECT_GE(r.relocalised, 1u) << b.methods[0].note;
  EXPECT_LT(r.worst_in_gap, 0.5) << "the INS alone for 5 s";
  EXPECT_LT(r.worst_after_recovery, 3.0 * r.clean_worst_after + 0.05)
      << "clean " << r.clean_worst_after << " m; " << b.methods[0].note;
}

}  // namespace
}  // namespace fednav::pipeline
