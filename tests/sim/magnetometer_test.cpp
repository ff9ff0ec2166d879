// The magnetometer model: the ideal reading is the world field in the body frame; the errors are a
// constant hard-iron offset per seed, white noise of the configured σ and quantisation.
#include <fednav/sim/imu_model.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace fednav::sim {
namespace {

NavState state_at(double time, const SO3& R_world_body) {
  NavState s;
  s.time = time;
  s.T_world_body = SE3(R_world_body, Eigen::Vector3d(1, 2, 0.1));
  return s;
}

TEST(Magnetometer, IdealReadingIsTheWorldFieldRotatedIntoTheBody) {
  MagModelConfig config;
  config.errors = false;
  MagSimulator mag(config, 1);
  for (const SO3& R :
       {SO3(), SO3::rot_z(0.7), SO3::rot_z(-2.0) * SO3::rot_x(0.3), SO3::exp(Eigen::Vector3d(0.4, -1.1, 2.5))}) {
    const Eigen::Vector3d m = mag.measure(state_at(0.0, R)).field;
    EXPECT_LT((m - R.matrix().transpose() * config.field_world).norm(), 1e-12);
    EXPECT_NEAR(m.norm(), config.field_world.norm(), 1e-12);
  }
  // Facing north (yaw 90° in ENU): the horizontal field lies along the body's +x.
  const Eigen::Vector3d north = mag.measure(state_at(0.0, SO3::rot_z(std::numbers::pi / 2))).field;
  EXPECT_NEAR(north.x(), config.field_world.y(), 1e-12);
  EXPECT_NEAR(north.y(), 0.0, 1e-12);
}

TEST(Magnetometer, NoiseHardIronAndQuantisationHaveTheConfiguredStatistics) {
  const MagModelConfig config;
  const SO3 R = SO3::rot_z(0.4) * SO3::rot_y(0.05);
  const Eigen::Vector3d ideal = R.matrix().transpose() * config.field_world;
  MagSimulator mag(config, 7);
  const int n = 20000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d m = mag.measure(state_at(k / config.rate_hz, R)).field;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::remainder(m[i], config.quantum), 0.0, 1e-9) << "not on the LSB grid";
    sum += m;
    sum2 += m.cwiseProduct(m);
  }
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Vector3d sigma = (sum2 / n - mean.cwiseProduct(mean)).cwiseSqrt();
  // White noise plus the quantisation's uniform error (LSB²/12).
  const double expected = std::sqrt(config.noise_sigma * config.noise_sigma + config.quantum * config.quantum / 12.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(sigma[i], expected, 0.03 * expected) << i;
  // The offset from the ideal reading is constant per seed (hard iron), of the configured size over seeds.
  const Eigen::Vector3d offset = mean - ideal;
  EXPECT_GT(offset.norm(), 0.05);
  double offset_sum2 = 0.0;
  const int seeds = 400;
  for (int seed = 0; seed < seeds; ++seed) {
    MagSimulator other(config, 1000 + static_cast<std::uint64_t>(seed));
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (int k = 0; k < 50; ++k) m += other.measure(state_at(k / config.rate_hz, R)).field / 50.0;
    offset_sum2 += (m - ideal).squaredNorm() / 3.0;
  }
  const double per_axis = std::sqrt(offset_sum2 / seeds);  // hard iron plus the averaged noise
  const double expected_offset =
      std::sqrt(config.hard_iron_sigma * config.hard_iron_sigma + expected * expected / 50.0);
  EXPECT_NEAR(per_axis, expected_offset, 0.1 * expected_offset);
  MagSimulator a(config, 3), b(config, 3);
  EXPECT_EQ(a.measure(state_at(0.0, R)).field, b.measure(state_at(0.0, R)).field) << "same seed, same readings";
}

}  // namespace
}  // namespace fednav::sim
