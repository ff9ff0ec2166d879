// Can any filter meet the fusion's two targets together, "fused ≤ 0.5 × LiDAR-only" and "a 20 s
// camera blackout raises the mean error by under 10 %" (docs/fusion.md)? An exact answer for the linear-Gaussian case,
// where the Kalman filter is the optimal estimator and its covariance is the error's, so no Monte Carlo is needed: a
// 1-D along-track model over a grid of sensor qualities, each run as its Riccati recursion.
//
//   state  [p, v, b_a, b_L]: position, velocity, accelerometer bias, LiDAR error
//   IMU    v' = a_meas − b_a + w,  w white (density σ_w), b_a constant (turn-on σ 0.02 m/s²)
//   LiDAR  z = p + b_L + n, n 2 cm white at 10 Hz; b_L Gauss-Markov (τ, stationary σ) or, τ = ∞, a
//          random walk of σ m/√s from zero (an odometry; 0.03 m/√s ≈ the scenario's 0.05 m/√m at 0.35 m/s)
//   VO     z = v + n (metric: the most a camera could give) at 10 Hz, σ_v
//
// The mean error of a run is the mean of σ_p(t) over [0, 120 s]; the blackout is [42 s, 62 s], as in
// bench_fusion. Prints, for every LiDAR and for classes of them, how many configurations reach
// "fused ≤ 0.5 × LiDAR-only", how many of those also keep the blackout under +10 %, the cheapest
// blackout at the ratio, and what the LiDARs that meet both have in common. The model is kinder
// than the robot: no heading, no bias walk, a metric VO.
//
//   build/bench/bench_fusion_targets
#include <CLI/CLI.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace {

using Matrix4 = Eigen::Matrix4d;
using Vector4 = Eigen::Vector4d;

constexpr double kDuration = 120.0, kStep = 0.1;  // s; every sensor at 10 Hz
constexpr double kBlackoutStart = 42.0, kBlackoutLength = 20.0;

struct Sensors {
  double imu_noise;    ///< σ_w, m/s²/√Hz
  double vo_noise;     ///< σ_v, m/s at 10 Hz
  double lidar_tau;    ///< s; infinity: a random walk
  double lidar_sigma;  ///< m (Gauss-Markov, stationary) or m/√s (walk)
};

void update(Matrix4& P, const Vector4& h, double variance) {
  const Vector4 Ph = P * h;
  P -= Ph * Ph.transpose() / (h.dot(Ph) + variance);
}

// Mean σ_p of the optimal filter over the run: with or without the VO, with or without the blackout.
double mean_position_sigma(const Sensors& s, bool vo, bool blackout) {
  const bool walk = !std::isfinite(s.lidar_tau);
  const double phi = walk ? 1.0 : std::exp(-kStep / s.lidar_tau);
  Matrix4 F = Matrix4::Identity();
  F(0, 1) = kStep;
  F(0, 2) = -0.5 * kStep * kStep;
  F(1, 2) = -kStep;
  F(3, 3) = phi;
  Matrix4 Q = Matrix4::Zero();
  const double q = s.imu_noise * s.imu_noise;
  Q(0, 0) = q * std::pow(kStep, 3) / 3.0;
  Q(0, 1) = Q(1, 0) = q * kStep * kStep / 2.0;
  Q(1, 1) = q * kStep;
  Q(3, 3) = s.lidar_sigma * s.lidar_sigma * (walk ? kStep : 1.0 - phi * phi);
  Matrix4 P = Matrix4::Zero();
  P.diagonal() << 1e-8, 1e-4, 0.02 * 0.02, walk ? 1e-12 : s.lidar_sigma * s.lidar_sigma;
  double sum = 0.0;
  int n = 0;
  for (double t = kStep; t <= kDuration + 1e-9; t += kStep, ++n) {
    P = F * P * F.transpose() + Q;
    update(P, Vector4(1.0, 0.0, 0.0, 1.0), 0.02 * 0.02);
    const bool blind = blackout && t >= kBlackoutStart && t < kBlackoutStart + kBlackoutLength;
    if (vo && !blind) update(P, Vector4(0.0, 1.0, 0.0, 0.0), s.vo_noise * s.vo_noise);
    sum += std::sqrt(std::max(P(0, 0), 0.0));
  }
  return sum / n;
}

struct Outcome {
  Sensors sensors;
  double ratio, cost;
};

void print(const char* what, const Outcome& o) {
  std::printf(
      "  %s: ratio %.2f, blackout %+.1f %% (IMU %.4f m/s^2/sqrt(Hz), VO %.3f m/s, LiDAR tau %g s, sigma %.3f)\n", what,
      o.ratio, 100.0 * o.cost, o.sensors.imu_noise, o.sensors.vo_noise, o.sensors.lidar_tau, o.sensors.lidar_sigma);
}

// Counts of one class of configurations: how many reach the ratio, how many meet both targets, the
// cheapest blackout at the ratio, and the longest-memory, least-noisy LiDAR among those meeting both.
void summarise(const char* name, const std::vector<Outcome>& outcomes, bool (*member)(const Sensors&)) {
  int count = 0, reach = 0, both = 0;
  const Outcome* cheapest = nullptr;
  double longest_tau = 0.0, smallest_sigma = std::numeric_limits<double>::infinity();
  for (const Outcome& o : outcomes) {
    if (!member(o.sensors)) continue;
    ++count;
    if (o.ratio > 0.5) continue;
    ++reach;
    if (!cheapest || o.cost < cheapest->cost) cheapest = &o;
    if (o.cost < 0.1) {
      ++both;
      longest_tau = std::max(longest_tau, o.sensors.lidar_tau);
      smallest_sigma = std::min(smallest_sigma, o.sensors.lidar_sigma);
    }
  }
  std::printf("%s: %d configurations, %d reach fused <= 0.5 x LiDAR-only, %d of them with a blackout under +10 %%\n",
              name, count, reach, both);
  if (cheapest) print("cheapest blackout at <= 0.5", *cheapest);
  if (both > 0) std::printf("  those meeting both: LiDAR tau <= %g s, sigma >= %.3f m\n", longest_tau, smallest_sigma);
}

// Every configuration of the grid: IMU noise, metric VO noise, LiDAR memory and σ.
std::vector<Outcome> sweep() {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Outcome> outcomes;
  for (double imu : {0.0005, 0.001, 0.002, 0.003, 0.005, 0.01, 0.02, 0.05}) {
    for (double vo = 0.002; vo < 0.5; vo *= 1.25) {
      for (double tau : {0.3, 0.5, 1.0, 1.5, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 20.0, 40.0, 60.0, 120.0, 300.0, inf}) {
        for (double sigma = 0.01; sigma < 1.0; sigma *= 1.5) {
          const Sensors s{imu, vo, tau, sigma};
          const double lidar_only = mean_position_sigma(s, false, false);
          const double fused = mean_position_sigma(s, true, false);
          const double blind = mean_position_sigma(s, true, true);
          outcomes.push_back({s, fused / lidar_only, blind / fused - 1.0});
        }
      }
    }
  }
  return outcomes;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The fusion targets against each other, by the exact linear-Gaussian filter over a grid of sensors"};
  CLI11_PARSE(app, argc, argv);
  const std::vector<Outcome> outcomes = sweep();
  std::printf(
      "The fusion targets (the half-LiDAR-error target against the <10 %% blackout target), exact linear-Gaussian "
      "check "
      "(optimal filter, 1-D along track, %zu configurations:\n"
      "IMU 0.0005-0.05 m/s^2/sqrt(Hz), metric VO 0.002-0.5 m/s, LiDAR tau 0.3 s to a random walk, sigma 0.01-1)\n\n",
      outcomes.size());
  summarise("every LiDAR", outcomes, [](const Sensors&) { return true; });
  summarise("LiDAR odometry (a random walk)", outcomes, [](const Sensors& s) { return !std::isfinite(s.lidar_tau); });
  summarise("bounded LiDAR, memory >= 10 s", outcomes,
            [](const Sensors& s) { return std::isfinite(s.lidar_tau) && s.lidar_tau >= 10.0; });
  summarise("bounded LiDAR, memory < 10 s", outcomes, [](const Sensors& s) { return s.lidar_tau < 10.0; });
  summarise("IMU of the scenario's class or worse (>= 0.003)", outcomes,
            [](const Sensors& s) { return s.imu_noise >= 0.003; });
  return 0;
}
