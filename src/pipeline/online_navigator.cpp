#include <fednav/core/error.hpp>
#include <fednav/core/euler.hpp>
#include <fednav/pipeline/initial_state.hpp>
#include <fednav/pipeline/online_navigator.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <numeric>
#include <utility>

namespace fednav::pipeline {
namespace {

using Measurement = std::variant<ImuSample, LidarScan, CameraFrame>;

// The recording's order of sensors at one stamp (io::DatasetStream): IMU, LiDAR, camera.
Sensor sensor_of(const Measurement& m) { return static_cast<Sensor>(m.index()); }
Time time_of(const Measurement& m) {
  return std::visit([](const auto& x) { return x.time; }, m);
}

bool uses(const NavigatorConfig& c, Sensor s) {
  return s == Sensor::kImu ? c.use_imu : s == Sensor::kLidar ? c.use_lidar : c.use_camera;
}

}  // namespace

struct OnlineNavigator::Impl {
  OnlineNavigatorConfig config;
  SensorRig rig;
  // The tie order: (stamp, sensor, arrival).
  std::map<std::tuple<Time, int, std::uint64_t>, Measurement> held;
  std::optional<Time> newest;
  std::uint64_t arrivals = 0;
  // Before the start: what left the tie order, and the IMU samples the alignment looks at.
  std::vector<Measurement> waiting;
  std::vector<ImuSample> imu;
  std::vector<NavState> references;
  Time next_check = -std::numeric_limits<double>::infinity();
  std::string alignment_error;
  std::unique_ptr<Navigator> navigator;
  std::optional<ins::InsState> start;
  std::function<void(const NavigatorOutput&)> output;
  std::function<void(Sensor, const AddResult&)> refusal;
  // A federation's main filter, from its start until every sub-filter has sent a solution: the
  // IMU samples held, and each sub-filter's latest solution time.
  bool gating = false;
  std::deque<ImuSample> gated;
  std::array<std::optional<Time>, fusion::kSubFilterCount> solved;

  AddResult add(Measurement m);
  void release(bool all);
  void take(Measurement m);
  void feed(Measurement m);
  void try_start();
  void begin(const ins::AlignmentResult& aligned);
  void begin_from(const fusion::FusionReset& reset);
  // Main filter at its start: feeds the held IMU samples the sub-filters' solutions have passed.
  void release_gated();
  void run_from(const ins::InsState& state, std::optional<Time> drop_before);
  [[nodiscard]] fusion::FederationRole role() const { return config.navigator.filter.role; }
};

AddResult OnlineNavigator::Impl::add(Measurement m) {
  const Time t = time_of(m);
  const Sensor s = sensor_of(m);
  if (!std::isfinite(t)) return {AddOutcome::kBadData, std::string(to_string(s)) + ": non-finite time"};
  if (!uses(config.navigator, s)) return {AddOutcome::kUnusedSensor, std::string(to_string(s)) + ": not configured"};
  held.emplace(std::make_tuple(t, static_cast<int>(s), arrivals++), std::move(m));
  newest = std::max(newest.value_or(t), t);
  release(false);
  return {};
}

void OnlineNavigator::Impl::release(bool all) {
  while (!held.empty()) {
    auto first = held.begin();
    if (!all && std::get<0>(first->first) >= *newest - config.tie_window) return;
    Measurement m = std::move(first->second);
    held.erase(first);
    take(std::move(m));
  }
}

void OnlineNavigator::Impl::take(Measurement m) {
  if (navigator) return feed(std::move(m));
  if (const auto* sample = std::get_if<ImuSample>(&m)) imu.push_back(*sample);
  const bool is_imu = std::holds_alternative<ImuSample>(m);
  waiting.push_back(std::move(m));
  if (is_imu && role() != fusion::FederationRole::kSubFilter) try_start();
}

void OnlineNavigator::Impl::feed(Measurement m) {
  const Sensor s = sensor_of(m);
  // As fednav run: the INS starts at the still window's end, the front ends see everything.
  if (s == Sensor::kImu && !(time_of(m) > start->time)) return;
  if (gating && s == Sensor::kImu) {
    gated.push_back(std::get<ImuSample>(m));
    return release_gated();
  }
  const AddResult r = std::visit([this](auto& x) { return navigator->add(std::move(x)); }, m);
  if (!r.accepted() && refusal) refusal(s, r);
}

// The first still interval can no longer grow once a whole window of motion follows it.
void OnlineNavigator::Impl::try_start() {
  const Time latest = imu.back().time;
  if (latest < next_check) return;
  next_check = latest + config.align_check_period;
  const std::vector<ins::TimeInterval> still = ins::detect_still_intervals(imu, config.still);
  if (still.empty() || still.front().end + config.still.window >= latest) return;
  ins::AlignmentConfig alignment;
  alignment.still = config.still;
  alignment.initial_yaw = 0.0;
  try {
    begin(ins::align_static(imu, {}, alignment));
  } catch (const Error& e) {
    alignment_error = e.what();
  }
}

void OnlineNavigator::Impl::begin(const ins::AlignmentResult& aligned) {
  ins::InsState state = aligned.state;
  EulerZYX angles = to_euler_zyx(state.R_nav_body);  // roll and pitch from the levelling
  angles.yaw = config.start_yaw;
  state.p_nav = config.start_position;
  if (!references.empty()) {  // as initial_state() takes the ground truth
    const NavState at = state_at(references, state.time).value_or(references.front());
    angles.yaw = to_euler_zyx(at.T_world_body.rotation()).yaw;
    state.p_nav = at.T_world_body.translation();
    references.clear();
  }
  state.R_nav_body = from_euler_zyx(angles);
  run_from(state, std::nullopt);
}

void OnlineNavigator::Impl::release_gated() {
  const fusion::NavigatorConfig& f = navigator->config().filter;
  const bool expected[fusion::kSubFilterCount] = {f.use_lidar, f.use_visual, f.use_odometry, f.use_gnss};
  std::optional<Time> passed;  // every expected sub-filter's solutions have reached it
  bool all_started = true;
  for (std::size_t k = 0; k < fusion::kSubFilterCount; ++k) {
    if (!expected[k]) continue;
    all_started = all_started && solved[k].has_value();
    passed = solved[k] ? std::min(passed.value_or(*solved[k]), *solved[k]) : start->time;
  }
  const bool waited_enough = !gated.empty() && gated.back().time - start->time > config.federation_start_wait;
  while (!gated.empty() && (waited_enough || gated.front().time <= passed.value_or(start->time))) {
    const ImuSample sample = gated.front();
    gated.pop_front();
    const AddResult r = navigator->add(sample);
    if (!r.accepted() && refusal) refusal(Sensor::kImu, r);
  }
  // caught up: from here on the solutions are fused as they come
  if (gated.empty() && (all_started || waited_enough)) gating = false;
}

void OnlineNavigator::Impl::begin_from(const fusion::FusionReset& reset) {
  // started again, the sub-filter knows nothing of where the scans and images before it were taken
  const bool first = reset.sequence == 1;
  run_from(reset.state, first ? std::nullopt : std::optional<Time>(reset.time));
  (void)navigator->add(reset);
}

void OnlineNavigator::Impl::run_from(const ins::InsState& state, std::optional<Time> drop_before) {
  start = state;
  navigator = std::make_unique<Navigator>(config.navigator, rig, NavigatorStart{state});
  if (output) navigator->set_output(output);
  gating = config.navigator.filter.role == fusion::FederationRole::kMainFilter;
  if (drop_before) {
    std::erase_if(waiting, [&](const Measurement& m) { return time_of(m) < *drop_before; });
  }
  // The recording's order: by stamp, IMU before LiDAR before camera at one stamp (indices sorted:
  // the measurements are large).
  std::vector<Measurement> buffered = std::move(waiting);
  waiting.clear();
  imu.clear();
  imu.shrink_to_fit();
  std::vector<std::size_t> order(buffered.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&buffered](std::size_t a, std::size_t b) {
    return std::make_pair(time_of(buffered[a]), buffered[a].index()) <
           std::make_pair(time_of(buffered[b]), buffered[b].index());
  });
  for (std::size_t i : order) feed(std::move(buffered[i]));
}

OnlineNavigator::OnlineNavigator(const OnlineNavigatorConfig& config, const SensorRig& rig)
    : impl_(std::make_unique<Impl>()) {
  if (!config.navigator.use_imu) throw Error("online navigator: the IMU is needed (the start is a static alignment)");
  if (!(config.tie_window >= 0.0)) throw Error(fmt::format("online navigator: tie_window {} < 0", config.tie_window));
  if (!(config.align_check_period > 0.0))
    throw Error(fmt::format("online navigator: align_check_period {} <= 0", config.align_check_period));
  // A navigator built now checks the rest of the configuration at once (it is not used).
  (void)Navigator(config.navigator, rig, NavigatorStart{});
  impl_->config = config;
  impl_->rig = rig;
}

OnlineNavigator::~OnlineNavigator() = default;

AddResult OnlineNavigator::add(const ImuSample& sample) { return impl_->add(sample); }
AddResult OnlineNavigator::add(LidarScan scan) { return impl_->add(std::move(scan)); }
AddResult OnlineNavigator::add(CameraFrame frame) { return impl_->add(std::move(frame)); }

void OnlineNavigator::add_start_reference(const NavState& reference) {
  if (impl_->navigator) return;
  if (!impl_->references.empty() && !(reference.time > impl_->references.back().time)) return;
  impl_->references.push_back(reference);
}

AddResult OnlineNavigator::add(const fusion::LocalSolution& solution) {
  if (impl_->role() != fusion::FederationRole::kMainFilter)
    return {AddOutcome::kUnusedSensor, "local solution: not a federation's main filter"};
  Impl& i = *impl_;
  if (!i.navigator) return {AddOutcome::kTooLate, "local solution: the main filter has not started"};
  const AddResult r = i.navigator->add(solution);
  if (r.accepted()) i.solved[fusion::index(solution.id)] = solution.time;
  if (i.gating) i.release_gated();
  return r;
}

AddResult OnlineNavigator::add(const fusion::FusionReset& reset) {
  Impl& i = *impl_;
  if (i.role() != fusion::FederationRole::kSubFilter)
    return {AddOutcome::kUnusedSensor, "fusion reset: not a federation's sub-filter"};
  if (i.navigator) return i.navigator->add(reset);
  // the first reset that the IMU samples held cover (an INS started before them would bridge a gap)
  const auto first_imu = std::find_if(i.waiting.begin(), i.waiting.end(),
                                      [](const Measurement& m) { return std::holds_alternative<ImuSample>(m); });
  if (first_imu == i.waiting.end() || time_of(*first_imu) > reset.time)
    return {AddOutcome::kTooLate, "fusion reset: before the first IMU sample received"};
  i.begin_from(reset);
  return {};
}

std::vector<fusion::FusionReset> OnlineNavigator::take_fusion_resets() {
  return impl_->navigator ? impl_->navigator->take_fusion_resets() : std::vector<fusion::FusionReset>{};
}

std::vector<fusion::LocalSolution> OnlineNavigator::take_local_solutions() {
  return impl_->navigator ? impl_->navigator->take_local_solutions() : std::vector<fusion::LocalSolution>{};
}

void OnlineNavigator::flush() {
  impl_->release(true);
  if (impl_->gating) {
    impl_->gating = false;  // nothing more is coming: the held samples go in
    for (const ImuSample& s : std::exchange(impl_->gated, {})) (void)impl_->navigator->add(s);
  }
  if (impl_->navigator) impl_->navigator->flush();
}

void OnlineNavigator::set_output(std::function<void(const NavigatorOutput&)> callback) {
  impl_->output = std::move(callback);
  if (impl_->navigator) impl_->navigator->set_output(impl_->output);
}

void OnlineNavigator::set_refusal(std::function<void(Sensor, const AddResult&)> callback) {
  impl_->refusal = std::move(callback);
}

OnlinePhase OnlineNavigator::phase() const {
  return impl_->navigator ? OnlinePhase::kRunning : OnlinePhase::kWaitingForStill;
}

const Navigator* OnlineNavigator::navigator() const { return impl_->navigator.get(); }

std::optional<ins::InsState> OnlineNavigator::start() const { return impl_->start; }

std::string OnlineNavigator::status() const {
  const Impl& i = *impl_;
  if (i.navigator && i.role() == fusion::FederationRole::kSubFilter)
    return fmt::format("running since the main filter's reset at t = {:.3f} s", i.start->time);
  if (i.navigator) return fmt::format("running since the still start ended at t = {:.3f} s", i.start->time);
  if (i.role() == fusion::FederationRole::kSubFilter)
    return fmt::format("waiting for the main filter's first reset: {} measurements buffered", i.waiting.size());
  const double span = i.imu.size() >= 2 ? i.imu.back().time - i.imu.front().time : 0.0;
  std::string s = fmt::format("waiting for a still start followed by motion: {:.1f} s of IMU, {} measurements buffered",
                              span, i.waiting.size());
  if (!i.alignment_error.empty()) s += "; last alignment failed: " + i.alignment_error;
  return s;
}

}  // namespace fednav::pipeline
