// The noise-free IMU integrated by an independent RK4 strapdown follows the ground truth.
#include <fednav/sim/ground_truth.hpp>
#include <fednav/sim/imu_model.hpp>
#include <fednav/sim/path_yaml.hpp>
#include <fednav/sim/random.hpp>
#include <fednav/sim/realism.hpp>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace fednav::sim {
namespace {

constexpr double kGravity = 9.81;

struct Strapdown {
  Eigen::Quaterniond q;  // R_world_body
  Eigen::Vector3d v, p;
};

struct Rates {
  Eigen::Vector4d dq;
  Eigen::Vector3d dv, dp;
};

// ENU, g_w = (0, 0, −g): q̇ = ½ q ⊗ (0, ω), v̇ = R f + g_w, ṗ = v.
Rates derivative(const Eigen::Quaterniond& q, const Eigen::Vector3d& v, const ImuSample& m) {
  const Eigen::Quaterniond w(0.0, m.angular_velocity.x(), m.angular_velocity.y(), m.angular_velocity.z());
  Rates r;
  r.dq = 0.5 * (q * w).coeffs();
  r.dv = q.normalized() * m.specific_force + Eigen::Vector3d(0, 0, -kGravity);
  r.dp = v;
  return r;
}

Strapdown advance(const Strapdown& s, const Rates& r, double h) {
  Strapdown n;
  n.q.coeffs() = s.q.coeffs() + h * r.dq;
  n.v = s.v + h * r.dv;
  n.p = s.p + h * r.dp;
  return n;
}

// The sample at the midpoint of [k, k+1] by cubic (Lagrange) interpolation of samples k−1..k+2.
ImuSample midpoint(const std::vector<ImuSample>& m, std::size_t k) {
  const std::size_t a = k == 0 ? 0 : k - 1, b = k, c = k + 1, d = std::min(k + 2, m.size() - 1);
  ImuSample s;
  s.time = 0.5 * (m[b].time + m[c].time);
  s.angular_velocity =
      (-m[a].angular_velocity + 9 * m[b].angular_velocity + 9 * m[c].angular_velocity - m[d].angular_velocity) / 16;
  s.specific_force =
      (-m[a].specific_force + 9 * m[b].specific_force + 9 * m[c].specific_force - m[d].specific_force) / 16;
  return s;
}

TEST(ImuIntegration, NoiseFreeImuFollowsGroundTruthWithin1cmAfter60s) {
  const PathSpec path = load_path("zigzag");
  const GroundTruth truth(path.route(), path.motion);
  ASSERT_GT(truth.duration(), 60.0);
  const double rate = 200.0, h = 1.0 / rate;
  std::vector<ImuSample> imu;
  for (int k = 0; k <= 60 * 200 + 2; ++k) imu.push_back(ideal_imu(truth.at(k * h), kGravity));

  const NavState start = truth.at(0.0);
  Strapdown s{start.T_world_body.rotation().quaternion(), start.v_world, start.T_world_body.translation()};
  double max_error = 0.0;
  for (std::size_t k = 0; k < 60 * 200; ++k) {
    const ImuSample mid = midpoint(imu, k);
    const Rates k1 = derivative(s.q, s.v, imu[k]);
    const Strapdown s2 = advance(s, k1, h / 2);
    const Rates k2 = derivative(s2.q, s2.v, mid);
    const Strapdown s3 = advance(s, k2, h / 2);
    const Rates k3 = derivative(s3.q, s3.v, mid);
    const Strapdown s4 = advance(s, k3, h);
    const Rates k4 = derivative(s4.q, s4.v, imu[k + 1]);
    s.q.coeffs() += h / 6 * (k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq);
    s.q.normalize();
    s.v += h / 6 * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv);
    s.p += h / 6 * (k1.dp + 2 * k2.dp + 2 * k3.dp + k4.dp);
    max_error = std::max(max_error, (s.p - truth.at((k + 1) * h).T_world_body.translation()).norm());
  }
  const NavState end = truth.at(60.0);
  EXPECT_LT((s.p - end.T_world_body.translation()).norm(), 0.01);
  EXPECT_LT(max_error, 0.01);
  EXPECT_LT((s.v - end.v_world).norm(), 1e-3);
  EXPECT_LT(s.q.angularDistance(end.T_world_body.rotation().quaternion()), 1e-5);
  // The robot really moved: this is not a trivial pass.
  EXPECT_GT((end.T_world_body.translation() - start.T_world_body.translation()).norm(), 5.0);
}

TEST(ImuModel, StillLevelImuReadsGravityUp) {
  NavState still;
  const ImuSample s = ideal_imu(still, kGravity);
  EXPECT_NEAR(s.specific_force.z(), kGravity, 1e-12);
  EXPECT_NEAR(s.specific_force.head<2>().norm(), 0.0, 1e-12);
}

TEST(ImuModel, NoiseStatisticsMatchTheConfiguredDensity) {
  ImuModelConfig config;
  config.gyro.bias_instability = config.gyro.random_walk = config.gyro.turn_on_bias = 0.0;
  config.gyro.scale_factor = config.gyro.misalignment = config.gyro.quantum = 0.0;
  config.warm_up.enabled = false;
  ImuSimulator imu(config, 5);
  NavState still;
  double sum = 0.0, sum2 = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    still.time = k / config.rate_hz;
    const double x = imu.measure(still).angular_velocity.x();
    sum += x;
    sum2 += x * x;
  }
  const double sigma = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  const double expected = config.gyro.noise_density * std::sqrt(config.rate_hz);
  EXPECT_NEAR(sigma, expected, 0.03 * expected);
}

// Only the temperature drift: every other error off, white noise included.
ImuModelConfig warm_up_only() {
  ImuModelConfig config;
  for (TriadErrors* e : {&config.gyro, &config.accel}) {
    const double k = e->temperature_coefficient;
    *e = TriadErrors{};
    e->temperature_coefficient = k;
  }
  return config;
}

TEST(ImuModel, TemperatureDriftFollowsTheWarmUpCurveWithTheConfiguredCoefficient) {
  const ImuModelConfig config = warm_up_only();
  const WarmUp& w = config.warm_up;
  NavState still;
  const ImuSample at_start = ImuSimulator(config, 3).measure(still);
  EXPECT_NEAR(at_start.angular_velocity.norm(), 0.0, 1e-15);
  // The drift at each time is the coefficient times the warming since t = 0, on every axis.
  ImuSimulator imu(config, 3);
  still.time = 1000.0;
  const double warmed = w.above_ambient(1000.0) - w.above_ambient(0.0);
  const Eigen::Vector3d k = imu.measure(still).angular_velocity / warmed;
  for (double t : {10.0, 60.0, 300.0, 900.0}) {
    still.time = t;
    const Eigen::Vector3d drift = imu.measure(still).angular_velocity;
    const double expected =
        w.rise * (std::exp(-w.on_before / w.time_constant) - std::exp(-(t + w.on_before) / w.time_constant));
    EXPECT_LT((drift - expected * k).norm(), 1e-9 * k.norm()) << "t = " << t;
  }
  // The coefficients over many seeds have the configured σ.
  double sum2_gyro = 0.0, sum2_accel = 0.0;
  const int seeds = 400;
  for (int seed = 0; seed < seeds; ++seed) {
    ImuSimulator s(config, static_cast<std::uint64_t>(seed));
    const ImuSample m = s.measure(still);
    sum2_gyro += m.angular_velocity.squaredNorm();
    sum2_accel += (m.specific_force - Eigen::Vector3d(0, 0, config.gravity)).squaredNorm();
  }
  const double warmed_900 = w.above_ambient(900.0) - w.above_ambient(0.0);
  EXPECT_NEAR(std::sqrt(sum2_gyro / (3 * seeds)) / warmed_900, config.gyro.temperature_coefficient,
              0.1 * config.gyro.temperature_coefficient);
  EXPECT_NEAR(std::sqrt(sum2_accel / (3 * seeds)) / warmed_900, config.accel.temperature_coefficient,
              0.1 * config.accel.temperature_coefficient);
}

TEST(ImuModel, WithoutWarmUpThereIsNoTemperatureDrift) {
  ImuModelConfig config = warm_up_only();
  config.warm_up.enabled = false;
  ImuSimulator imu(config, 3);
  NavState still;
  for (double t : {0.0, 100.0, 1000.0}) {
    still.time = t;
    const ImuSample m = imu.measure(still);
    EXPECT_EQ(m.angular_velocity.norm(), 0.0);
    EXPECT_NEAR(m.specific_force.z(), config.gravity, 1e-12);
  }
}

}  // namespace
}  // namespace fednav::sim

namespace fednav::sim {
namespace {

TEST(Realism, AllanDeviationOfWhiteNoiseAndARandomWalkGivesTheirDensities) {
  // White noise of density N at rate f: σ(τ) = N/√τ. A random walk of density K: σ(τ) = K√(τ/3).
  const double rate = 100.0, density = 0.01, walk = 1e-3;
  Rng rng(1, 1);
  std::vector<double> white(200000), drifting(200000);
  double bias = 0.0;
  for (std::size_t k = 0; k < white.size(); ++k) {
    white[k] = density * std::sqrt(rate) * rng.normal();
    bias += walk / std::sqrt(rate) * rng.normal();
    drifting[k] = bias;
  }
  const std::vector<AllanPoint> curve = allan_deviation(white, rate);
  ASSERT_GT(curve.size(), 20U);
  for (const AllanPoint& p : curve) {
    if (p.tau <= 20.0) {
      EXPECT_NEAR(p.deviation * std::sqrt(p.tau), density, 0.1 * density) << p.tau;
    }
  }
  EXPECT_NEAR(allan_figures(curve).noise_density, density, 0.03 * density);
  EXPECT_NEAR(allan_figures(allan_deviation(drifting, rate)).random_walk, walk, 0.35 * walk);
}

}  // namespace
}  // namespace fednav::sim
