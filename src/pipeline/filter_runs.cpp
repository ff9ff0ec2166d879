#include <fednav/core/cpu_time.hpp>
#include <fednav/core/error.hpp>
#include <fednav/ins/strapdown.hpp>
#include <fednav/pipeline/filter_runs.hpp>


namespace fednav::pipeline {
namespace {

// Appends a pose when at least 1/rate has passed since the last one.
void record(Trajectory& trajectory, const NavState& state, double rate) {
  if (!trajectory.empty() && state.time - trajectory.times().back() < 1.0 / rate - 1e-9) return;
  trajectory.push_back(state.time, state.T_world_body);
}

}  // namespace

fusion::NavigatorConfig navigator_config(const io::Dataset& dataset, fusion::MainFilterMode mode) {
  fusion::NavigatorConfig config;
  config.mode = mode;
  config.record_history = false;
  if (const auto& imu = dataset.sensors().imu) {
    config.strapdown.nominal_period = 1.0 / imu->rate_hz;
    config.strapdown.frame.gravity_constant = imu->gravity;
    if (imu->gyroscope_noise_density > 0.0) config.imu_noise.gyro_noise_density = imu->gyroscope_noise_density;
    if (imu->accelerometer_noise_density > 0.0) config.imu_noise.accel_noise_density = imu->accelerometer_noise_density;
    if (imu->gyroscope_random_walk > 0.0) config.imu_noise.gyro_bias_random_walk = imu->gyroscope_random_walk;
    if (imu->accelerometer_random_walk > 0.0) config.imu_noise.accel_bias_random_walk = imu->accelerometer_random_walk;
  }
  // Sub-filter 2 as our direct VO behaves on the simulated office (docs/pipeline.md): velocity
  // errors of 0.07–0.15 m/s (median, 3-frame differences) and a scale that wanders by tens of per
  // cent over a minute, not the paper's few per cent.
  config.visual.velocity_noise = 0.15;
  config.visual.scale_markov_sigma = 0.3;
  config.visual.scale_tau = 30.0;
  return config;
}

FilterRun run_free_ins(const io::Dataset& dataset, const ins::InsState& initial, double output_rate) {
  ins::StrapdownConfig config = navigator_config(dataset, fusion::MainFilterMode::kClassic).strapdown;
  ins::Strapdown ins(config, initial);
  FilterRun run;
  const double start = thread_cpu_seconds();
  record(run.trajectory, ins::to_nav_state(ins.state()), output_rate);
  for (const ImuSample& sample : dataset.imu()) {
    if (sample.time <= initial.time) continue;
    ins.propagate(sample);
    record(run.trajectory, ins::to_nav_state(ins.state()), output_rate);
  }
  run.seconds = thread_cpu_seconds() - start;
  return run;
}

FilterRun run_navigator(const io::Dataset& dataset, const fusion::NavigatorConfig& config,
                        const ins::InsState& initial, const std::vector<fusion::LidarFix>& lidar,
                        const std::vector<fusion::VisualFix>& visual, double output_rate) {
  fusion::FederatedNavigator navigator(config, initial);
  FilterRun run;
  const double start = thread_cpu_seconds();
  std::size_t next_lidar = 0, next_visual = 0;
  auto skip_before = [&](auto& list, std::size_t& next) {
    while (next < list.size() && list[next].time <= initial.time) ++next;
  };
  skip_before(lidar, next_lidar);
  skip_before(visual, next_visual);
  record(run.trajectory, navigator.state(), output_rate);
  for (const ImuSample& sample : dataset.imu()) {
    if (sample.time <= initial.time) continue;
    navigator.add_imu(sample);
    const Time now = navigator.ins_state().time;
    // Fixes up to the INS time, in time order across both sensors.
    while (true) {
      const bool l = next_lidar < lidar.size() && lidar[next_lidar].time <= now;
      const bool v = next_visual < visual.size() && visual[next_visual].time <= now;
      if (!l && !v) break;
      if (l && (!v || lidar[next_lidar].time <= visual[next_visual].time)) {
        if (navigator.add_lidar(lidar[next_lidar++]).outcome == fusion::FixOutcome::kMonitored) ++run.excluded_fixes[0];
      } else {
        if (navigator.add_visual(visual[next_visual++]).outcome == fusion::FixOutcome::kMonitored) ++run.excluded_fixes[1];
      }
    }
    record(run.trajectory, navigator.state(), output_rate);
  }
  run.seconds = thread_cpu_seconds() - start;
  run.stats = navigator.stats();
  run.scale_error = navigator.scale_error();
  return run;
}

}  // namespace fednav::pipeline
