// The federation over processes with the front ends (pipeline::federation_member): a main-filter
// navigator and the LiDAR's and camera's sub-filter navigators, the messages passed between them
// as they come out, against the one-process federated navigator of `fednav run`.
#include "support/test_data.hpp"

#include <fednav/io/dataset.hpp>
#include <fednav/pipeline/initial_state.hpp>
#include <fednav/pipeline/navigator.hpp>
#include <fednav/pipeline/run.hpp>
#include <fednav/sim/simulator.hpp>

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <variant>

namespace fednav::pipeline {
namespace {

const io::Dataset& office() {
  static const io::Dataset dataset = [] {
    sim::SimulationConfig sim;
    sim.duration = 24.0;
    sim.pictures = false;
    sim.sensors.camera.width = 160, sim.sensors.camera.height = 120;
    sim.sensors.camera.fx = sim.sensors.camera.fy = 115.0;
    sim.sensors.camera.cx = 80.0, sim.sensors.camera.cy = 60.0;
    const std::string dir = test::scratch_dir("federation_office");
    (void)sim::simulate(sim, dir);
    return io::Dataset::open(dir);
  }();
  return dataset;
}

NavigatorConfig federated_config(const io::Dataset& data) {
  std::string why;
  RunConfig run_config;
  const std::optional<NavigatorConfig> c = method_config(Method::kFederated, run_config, available_sensors(data), why);
  EXPECT_TRUE(c.has_value()) << why;
  return *c;
}

// The three members, each taking what the recording gives it, the messages handed on at once.
class Members {
 public:
  Members(const NavigatorConfig& whole, const SensorRig& rig, const ins::InsState& start)
      : main_(federation_member(whole, fusion::FederationRole::kMainFilter), rig, {start}) {
    const fusion::FusionReset first = main_.take_fusion_resets().at(0);
    for (Sensor s : {Sensor::kLidar, Sensor::kCamera}) {
      subs_.push_back(std::make_unique<Navigator>(federation_member(whole, fusion::FederationRole::kSubFilter, s), rig,
                                                  NavigatorStart{first.state}));
      EXPECT_TRUE(subs_.back()->add(first).accepted());
    }
  }
  void add(const ImuSample& s) {
    (void)main_.add(s);
    for (auto& sub : subs_) (void)sub->add(s);
    route();
  }
  void add(LidarScan scan) {
    (void)subs_[0]->add(std::move(scan));
    route();
  }
  void add(CameraFrame frame) {
    (void)subs_[1]->add(std::move(frame));
    route();
  }
  void flush() {
    for (auto& sub : subs_) sub->flush();
    route();
    main_.flush();
  }
  Navigator& main() { return main_; }
  std::size_t refused = 0;

 private:
  void route() {
    for (bool moved = true; moved;) {
      moved = false;
      for (auto& sub : subs_) {
        for (const fusion::LocalSolution& s : sub->take_local_solutions()) {
          refused += !main_.add(s).accepted();
          moved = true;
        }
      }
      for (const fusion::FusionReset& r : main_.take_fusion_resets()) {
        for (auto& sub : subs_) refused += !sub->add(r).accepted();
      }
    }
  }
  Navigator main_;
  std::vector<std::unique_ptr<Navigator>> subs_;
};

template <class Sink>
void replay(const io::Dataset& data, Time start, Sink& sink) {
  io::DatasetStream stream = data.stream();
  while (auto m = stream.next()) {
    if (const auto* imu = std::get_if<ImuSample>(&*m)) {
      if (imu->time > start) sink.add(*imu);
    } else if (auto* scan = std::get_if<LidarScan>(&*m)) {
      sink.add(std::move(*scan));
    } else if (auto* frame = std::get_if<CameraFrame>(&*m)) {
      sink.add(std::move(*frame));
    }
  }
  sink.flush();
}

// Mean horizontal error of the outputs of `nav` against the ground truth, at 10 Hz.
class ErrorRecorder {
 public:
  ErrorRecorder(const io::Dataset& data, Navigator& nav) {
    nav.set_output([this, &data](const NavigatorOutput& out) {
      if (out.time < next_) return;
      next_ = out.time + 0.1;
      if (const auto gt = groundtruth_at(data, out.time)) {
        sum_ += (out.state.T_world_body.translation() - gt->T_world_body.translation()).head<2>().norm();
        ++count_;
      }
    });
  }
  [[nodiscard]] double mean() const { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  [[nodiscard]] std::size_t count() const { return count_; }

 private:
  double next_ = 0.0, sum_ = 0.0;
  std::size_t count_ = 0;
};

struct Whole {
  Navigator& nav;
  void add(const ImuSample& s) { (void)nav.add(s); }
  void add(LidarScan s) { (void)nav.add(std::move(s)); }
  void add(CameraFrame f) { (void)nav.add(std::move(f)); }
  void flush() { nav.flush(); }
};

TEST(FederationMembers, GiveTheOneProcessNavigatorsAccuracy) {
  const io::Dataset& data = office();
  const NavigatorConfig config = federated_config(data);
  const InitialState init = initial_state(data);
  Navigator whole_nav(config, sensor_rig(data), {init.state});
  ErrorRecorder whole_error(data, whole_nav);
  Whole whole{whole_nav};
  replay(data, init.state.time, whole);

  Members members(config, sensor_rig(data), init.state);
  ErrorRecorder federated_error(data, members.main());
  replay(data, init.state.time, members);

  ASSERT_GT(federated_error.count(), 100u);
  EXPECT_EQ(members.refused, 0u);
  const fusion::FederatedNavigator& main = *members.main().filter();
  EXPECT_GT(main.stats().updates[fusion::index(fusion::SubFilterKind::kLidar)], 100u);
  EXPECT_GT(main.stats().updates[fusion::index(fusion::SubFilterKind::kVisual)], 20u);
  EXPECT_LT(federated_error.mean(), 1.05 * whole_error.mean())
      << "m, against " << whole_error.mean() << " m in one process";
}

}  // namespace
}  // namespace fednav::pipeline
