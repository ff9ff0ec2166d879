// The federation over processes (fusion/federation.hpp): a main filter and two sub-filters, each a
// FederatedNavigator of its role, exchanging LocalSolutions and FusionResets, against the one
// navigator that holds them all.

#include <fednav/core/error.hpp>
#include <fednav/fusion/federated_navigator.hpp>

#include "fusion/synthetic_scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

namespace fednav::fusion {
namespace {

using synthetic::Scenario;

NavigatorConfig role_config(NavigatorConfig c, FederationRole role, std::optional<SubFilterKind> sensor) {
  c.role = role;
  if (sensor) {
    c.use_lidar = *sensor == SubFilterKind::kLidar;
    c.use_visual = *sensor == SubFilterKind::kVisual;
    c.use_odometry = false;
    c.use_gnss = false;
  }
  return c;
}

// Three navigators and the messages between them, each held for a number of IMU samples (0: at once).
class Federation {
 public:
  Federation(const NavigatorConfig& c, const ins::InsState& initial, int solution_delay, int reset_delay)
      : config_(c),
        main_(role_config(c, FederationRole::kMainFilter, std::nullopt), initial),
        solution_delay_(solution_delay),
        reset_delay_(reset_delay) {
    const FusionReset start = main_.take_fusion_resets().at(0);
    lidar_ = start_sub_filter(SubFilterKind::kLidar, start);
    visual_ = start_sub_filter(SubFilterKind::kVisual, start);
  }

  void add_imu(const ImuSample& s, bool nonholonomic) {
    ++step_;
    main_.add_imu(s);
    if (nonholonomic) (void)main_.add_nonholonomic(main_.ins_state().time);
    if (lidar_) lidar_->add_imu(s);
    if (visual_) visual_->add_imu(s);
    deliver();
  }
  void add_lidar(const LidarFix& f) {
    if (lidar_) (void)lidar_->add_lidar(f);
    deliver();
  }
  void add_visual(const VisualFix& f) {
    if (visual_) (void)visual_->add_visual(f);
    deliver();
  }
  // The visual sub-filter's process ends; its messages in flight are lost.
  void kill_visual() {
    visual_.reset();
    std::erase_if(solutions_, [](const auto& m) { return m.second.id == SubFilterKind::kVisual; });
  }
  // It starts again from the main filter's latest reset.
  void restart_visual() { restart_pending_ = true; }

  [[nodiscard]] const FederatedNavigator& main() const { return main_; }

 private:
  std::unique_ptr<FederatedNavigator> start_sub_filter(SubFilterKind kind, const FusionReset& r) {
    auto f = std::make_unique<FederatedNavigator>(role_config(config_, FederationRole::kSubFilter, kind), r.state);
    EXPECT_TRUE(f->add_fusion_reset(r));
    return f;
  }
  void deliver() {
    for (bool moved = true; moved;) {
      moved = false;
      for (FederatedNavigator* sub : {lidar_.get(), visual_.get()}) {
        if (!sub) continue;
        for (LocalSolution& s : sub->take_local_solutions()) solutions_.emplace_back(step_ + solution_delay_, s);
      }
      while (!solutions_.empty() && solutions_.front().first <= step_) {
        (void)main_.add_local_solution(solutions_.front().second);
        solutions_.pop_front();
        moved = true;
      }
      for (FusionReset& r : main_.take_fusion_resets()) {
        if (restart_pending_) {
          visual_ = start_sub_filter(SubFilterKind::kVisual, r);
          restart_pending_ = false;
        }
        resets_.emplace_back(step_ + reset_delay_, r);
      }
      while (!resets_.empty() && resets_.front().first <= step_) {
        for (FederatedNavigator* sub : {lidar_.get(), visual_.get()}) {
          if (sub) (void)sub->add_fusion_reset(resets_.front().second);
        }
        resets_.pop_front();
        moved = true;
      }
    }
  }

  NavigatorConfig config_;
  FederatedNavigator main_;
  std::unique_ptr<FederatedNavigator> lidar_, visual_;
  int solution_delay_, reset_delay_;
  long step_ = 0;
  std::deque<std::pair<long, LocalSolution>> solutions_;
  std::deque<std::pair<long, FusionReset>> resets_;
  bool restart_pending_ = false;
};

// Feeds `sc` in time order, the non-holonomic constraint at 10 Hz, to `add_imu(s, nhc)`,
// `add_lidar`, `add_visual`; `position()` after every sample against the truth.
template <class Sink, class Position>
std::vector<double> feed(const Scenario& sc, Sink& sink, Position position,
                         const std::function<void(double)>& at = {}) {
  std::vector<double> errors;
  std::size_t li = 0, vi = 0;
  for (std::size_t k = 0; k < sc.imu.size(); ++k) {
    const double t = sc.imu[k].time;
    if (at) at(t);
    sink.add_imu(sc.imu[k], k % 20 == 10);
    while (li < sc.lidar.size() && sc.lidar[li].time <= t + 1e-9) sink.add_lidar(sc.lidar[li++]);
    while (vi < sc.visual.size() && sc.visual[vi].time <= t + 1e-9) sink.add_visual(sc.visual[vi++]);
    const Eigen::Vector3d p = position();
    errors.push_back((p - sc.truth[k].T_world_body.translation()).head<2>().norm());
  }
  return errors;
}

// The one-process navigator behind the same calls.
struct Whole {
  FederatedNavigator nav;
  void add_imu(const ImuSample& s, bool nonholonomic) {
    nav.add_imu(s);
    if (nonholonomic) (void)nav.add_nonholonomic(nav.ins_state().time);
  }
  void add_lidar(const LidarFix& f) { (void)nav.add_lidar(f); }
  void add_visual(const VisualFix& f) { (void)nav.add_visual(f); }
};

struct Case {
  synthetic::Config scenario;
  NavigatorConfig filter;
};

Case zigzag(double duration) {
  Case c;
  c.scenario.duration = duration;
  c.scenario.visual_every = 20;  // 10 Hz velocity fixes, as the pipeline's VO gives
  c.scenario.seed = 5;
  c.filter = synthetic::matching_config(c.scenario, MainFilterMode::kHybrid);
  c.filter.error_model = ins::ErrorModelKind::k15;
  c.filter.strapdown.hold_vertical = false;
  c.filter.record_history = false;
  return c;
}

double mean_of(const std::vector<double>& v) { return synthetic::mean(v); }

TEST(Federation, MessagesDeliveredAtOnceGiveTheOneProcessSolution) {
  const Case c = zigzag(60.0);
  const Scenario sc = synthetic::make_scenario(c.scenario);
  Whole whole{FederatedNavigator(c.filter, sc.initial)};
  std::vector<Eigen::Vector3d> expected;
  (void)feed(sc, whole, [&] {
    expected.push_back(whole.nav.state().T_world_body.translation());
    return expected.back();
  });
  Federation federation(c.filter, sc.initial, 0, 0);
  double largest = 0.0;
  std::size_t k = 0;
  (void)feed(sc, federation, [&] {
    const Eigen::Vector3d p = federation.main().state().T_world_body.translation();
    largest = std::max(largest, (p - expected[k++]).norm());
    return p;
  });
  EXPECT_LT(largest, 1e-6) << "m, largest distance between the fused positions";
  EXPECT_LT((federation.main().covariance() - whole.nav.covariance()).norm(), 1e-9);
  EXPECT_EQ(federation.main().stats().fusions, whole.nav.stats().fusions);
  EXPECT_EQ(federation.main().health(SubFilterKind::kLidar), Health::kHealthy);
  EXPECT_EQ(federation.main().health(SubFilterKind::kVisual), Health::kHealthy);
}

TEST(Federation, LateMessagesCostLittleAccuracy) {
  const Case c = zigzag(90.0);
  const Scenario sc = synthetic::make_scenario(c.scenario);
  Whole whole{FederatedNavigator(c.filter, sc.initial)};
  const double whole_error = mean_of(feed(sc, whole, [&] { return whole.nav.state().T_world_body.translation(); }));
  // solutions reach the main filter 5, 50, 100 ms after their epoch; resets the sub-filters 0, 10, 50 ms after theirs
  for (const auto& [solution_delay, reset_delay] : {std::pair{1, 0}, std::pair{10, 2}, std::pair{20, 10}}) {
    Federation federation(c.filter, sc.initial, solution_delay, reset_delay);
    const double federated_error =
        mean_of(feed(sc, federation, [&] { return federation.main().state().T_world_body.translation(); }));
    EXPECT_LT(federated_error, 1.05 * whole_error) << "m, against " << whole_error << " m in one process, delays "
                                                   << solution_delay << " and " << reset_delay << " IMU samples";
  }
}

TEST(Federation, AKilledSubFilterCostsNoMoreThanItsSensorsBlackout) {
  Case c = zigzag(90.0);
  const Scenario clean = synthetic::make_scenario(c.scenario);
  c.scenario.camera_blackout = {40.0, 10.0};
  const Scenario blackout = synthetic::make_scenario(c.scenario);
  Whole whole{FederatedNavigator(c.filter, blackout.initial)};
  const std::vector<double> in_process =
      feed(blackout, whole, [&] { return whole.nav.state().T_world_body.translation(); });
  Federation federation(c.filter, clean.initial, 0, 0);
  bool killed = false, restarted = false;
  std::optional<double> readmitted;
  const std::vector<double> distributed = feed(
      clean, federation, [&] { return federation.main().state().T_world_body.translation(); },
      [&](double t) {
        if (!killed && t >= 40.0) federation.kill_visual(), killed = true;
        if (!restarted && t >= 50.0) federation.restart_visual(), restarted = true;
        if (restarted && !readmitted && t > 50.1 &&
            federation.main().health(SubFilterKind::kVisual) == Health::kHealthy &&
            federation.main().stats().updates[index(SubFilterKind::kVisual)] > 0)
          readmitted = t;
      });
  ASSERT_TRUE(readmitted.has_value()) << "the restarted sub-filter never took part again";
  EXPECT_LT(*readmitted, 51.0);
  EXPECT_LT(mean_of(distributed), 1.05 * mean_of(in_process) + 1e-3)
      << "m, against " << mean_of(in_process) << " m with the camera blind for the same 10 s";
  EXPECT_LT(*std::max_element(distributed.begin(), distributed.end()),
            1.1 * *std::max_element(in_process.begin(), in_process.end()) + 5e-3);
}

TEST(Federation, RolesRefuseWhatIsNotTheirs) {
  const Case c = zigzag(4.0);
  const Scenario sc = synthetic::make_scenario(c.scenario);
  NavigatorConfig two = role_config(c.filter, FederationRole::kSubFilter, std::nullopt);
  EXPECT_THROW(FederatedNavigator(two, sc.initial), Error);  // two sensors in one sub-filter
  NavigatorConfig central = role_config(c.filter, FederationRole::kMainFilter, std::nullopt);
  central.mode = MainFilterMode::kCentralized;
  EXPECT_THROW(FederatedNavigator(central, sc.initial), Error);

  FederatedNavigator main(role_config(c.filter, FederationRole::kMainFilter, std::nullopt), sc.initial);
  FederatedNavigator lidar(role_config(c.filter, FederationRole::kSubFilter, SubFilterKind::kLidar), sc.initial);
  EXPECT_THROW((void)main.add_fusion_reset(FusionReset{}), Error);
  EXPECT_THROW((void)lidar.add_local_solution(LocalSolution{}), Error);
  for (int k = 0; k < 700; ++k) {  // 3.5 s: more than remote_horizon
    main.add_imu(sc.imu[k]);
    lidar.add_imu(sc.imu[k]);
  }
  LocalSolution s;
  s.time = main.ins_state().time;
  s.state = main.ins_state();
  s.P = Eigen::MatrixXd::Identity(3, 3);  // not the layout's size
  EXPECT_EQ(main.add_local_solution(s).outcome, FixOutcome::kRefusedNonFinite);
  s.P = Eigen::MatrixXd::Identity(15, 15) * 1e-4;
  s.time = sc.imu[0].time - 2.0;  // older than the kept IMU steps
  EXPECT_EQ(main.add_local_solution(s).outcome, FixOutcome::kRefusedTime);
  s.time = main.ins_state().time + 0.1;  // ahead of the INS: held until the INS is there
  EXPECT_EQ(main.add_local_solution(s).outcome, FixOutcome::kQueued);
  EXPECT_EQ(main.add_local_solution(s).outcome, FixOutcome::kRefusedTime) << "not newer than the one held";

  FusionReset r = main.take_fusion_resets().at(0);
  EXPECT_FALSE(lidar.add_fusion_reset(r)) << "the start's reset is older than the kept IMU steps";
  r.sequence = 7;
  r.time = lidar.ins_state().time;
  r.state = lidar.ins_state();
  r.state.p_nav.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(lidar.add_fusion_reset(r));
}

}  // namespace
}  // namespace fednav::fusion
