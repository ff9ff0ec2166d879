// Every analytic Jacobian of the sub-filter measurements (eqs. 12-13, 16-17) against central
// finite differences of the real nonlinear functions, for both error models.
#include <fednav/core/euler.hpp>
#include <fednav/fusion/attitude_jacobian.hpp>
#include <fednav/fusion/measurements.hpp>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <random>

namespace fednav::fusion {
namespace {

std::vector<SO3> sample_attitudes() {
  std::vector<SO3> out = {SO3(), SO3::rot_z(2.5), from_euler_zyx({-1.0, 0.4, -0.3}), from_euler_zyx({3.0, -1.2, 2.8})};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 20; ++i) out.push_back(from_euler_zyx({3.1 * u(rng), 1.3 * u(rng), 3.1 * u(rng)}));
  return out;
}

TEST(AttitudeJacobian, EulerJacobianMatchesFiniteDifferences) {
  constexpr double h = 1e-6;
  for (const SO3& R : sample_attitudes()) {
    const Eigen::Matrix3d J = J_euler_wrt_left_rotation(R);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
      Eigen::Vector3d d = euler_zyx_vector(SO3::exp(e) * R) - euler_zyx_vector(SO3::exp(-e) * R);
      for (int i = 0; i < 3; ++i) d[i] = wrap_angle(d[i]);
      EXPECT_LT((d / (2 * h) - J.col(k)).norm(), 1e-6 * (1.0 + J.col(k).norm())) << R.matrix();
    }
  }
}

// The INS state of a truth perturbed by an error vector in the layout's convention.
ins::InsState perturb(const InsLayout& L, const ins::InsState& truth, const Eigen::VectorXd& dx) {
  ins::InsState s = truth;
  for (int a = 0; a < L.axes(); ++a) {
    s.p_nav[a] += dx[L.position[a]];  // δp = p_ins − p_true
    s.v_nav[a] += dx[L.velocity[a]];
  }
  s.R_nav_body = SO3::exp(-dx.segment<3>(L.attitude)) * truth.R_nav_body;  // R_true = exp(φ) R_ins
  return s;
}

ins::InsState random_truth(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ins::InsState t;
  t.R_nav_body = from_euler_zyx({3.0 * u(rng), 0.5 * u(rng), 0.5 * u(rng)});
  t.v_nav = Eigen::Vector3d(u(rng), u(rng), 0.3 * u(rng));
  t.p_nav = Eigen::Vector3d(5 * u(rng), 5 * u(rng), u(rng));
  return t;
}

class MeasurementJacobian : public ::testing::TestWithParam<ins::ErrorModelKind> {};

TEST_P(MeasurementJacobian, LidarMatchesFiniteDifferences) {
  const InsLayout L = make_ins_layout(GetParam());
  const LidarErrorConfig config;
  const int m = 2 * L.axes() + 3;
  const int n = L.size + m;
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const ins::InsState truth = random_truth(rng);
    // z(x): INS from the INS part, LiDAR output = truth + its errors (X_L, LiDAR minus truth)
    auto z_of = [&](const Eigen::VectorXd& x) {
      const Eigen::VectorXd xl = x.tail(m);
      LidarFix fix;
      fix.p_nav = truth.p_nav;
      fix.v_nav = truth.v_nav;
      for (int a = 0; a < L.axes(); ++a) {
        fix.p_nav[a] += xl[a];
        fix.v_nav[a] += xl[L.axes() + a];
      }
      const Eigen::Vector3d e = euler_zyx_vector(truth.R_nav_body) + xl.tail<3>();
      fix.R_nav_body = from_euler_zyx({e[0], e[1], e[2]});
      return make_lidar_measurement(L, perturb(L, truth, x.head(L.size)), fix, config, L.size, n).z;
    };
    const LinearMeasurement lin = make_lidar_measurement(
        L, truth, LidarFix{0.0, truth.p_nav, truth.v_nav, truth.R_nav_body, {}, false}, config, L.size, n);
    ASSERT_EQ(lin.H.rows(), m);
    EXPECT_LT(lin.z.norm(), 1e-12);
    constexpr double h = 1e-6;
    for (int j = 0; j < n; ++j) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, j) * h;
      const Eigen::VectorXd col = (z_of(e) - z_of(-e)) / (2 * h);
      EXPECT_LT((col - lin.H.col(j)).norm(), 1e-6) << "column " << j << "\n"
                                                   << col.transpose() << "\n"
                                                   << lin.H.col(j).transpose();
    }
    EXPECT_EQ(lin.R.rows(), m);  // the configured noise (no covariance in the fix)
    EXPECT_NEAR(lin.R(0, 0), config.position_noise * config.position_noise, 1e-15);
  }
}

TEST_P(MeasurementJacobian, VisualMatchesFiniteDifferencesInBodyAndNavFrames) {
  const InsLayout L = make_ins_layout(GetParam());
  const VisualErrorConfig config;
  const int n = L.size + 2;
  std::mt19937 rng(5);
  for (VelocityFrame frame : {VelocityFrame::kBody, VelocityFrame::kNav}) {
    for (int trial = 0; trial < 10; ++trial) {
      ins::InsState truth = random_truth(rng);
      if (GetParam() == ins::ErrorModelKind::k12) truth.v_nav.z() = 0.0;  // the 12-state model is horizontal
      auto fix_of = [&](double k) {
        VisualFix fix;
        fix.frame = frame;
        fix.velocity =
            (1.0 + k) *
            (frame == VelocityFrame::kBody ? Eigen::Vector3d(truth.R_nav_body.inverse() * truth.v_nav) : truth.v_nav);
        return fix;
      };
      auto z_of = [&](const Eigen::VectorXd& x) {
        return make_visual_measurement(L, perturb(L, truth, x.head(L.size)), fix_of(x[L.size] + x[L.size + 1]), config,
                                       L.size, n)
            .z;
      };
      const LinearMeasurement lin = make_visual_measurement(L, truth, fix_of(0.0), config, L.size, n);
      EXPECT_LT(lin.z.norm(), 1e-12);
      constexpr double h = 1e-6;
      for (int j = 0; j < n; ++j) {
        const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, j) * h;
        const Eigen::VectorXd col = (z_of(e) - z_of(-e)) / (2 * h);
        EXPECT_LT((col - lin.H.col(j)).norm(), 1e-6) << "column " << j << " frame " << static_cast<int>(frame);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, MeasurementJacobian,
                         ::testing::Values(ins::ErrorModelKind::k12, ins::ErrorModelKind::k15));

TEST(Measurements, FixCovarianceIsUsedWhenGivenAndRotatedForBodyVelocities) {
  const InsLayout L = make_ins_layout(ins::ErrorModelKind::k15);
  ins::InsState s;
  s.R_nav_body = SO3::rot_z(0.5 * 3.141592653589793);
  LidarFix fix;
  fix.covariance = Eigen::Matrix<double, 9, 9>::Identity() * 0.04;
  const LinearMeasurement lidar = make_lidar_measurement(L, s, fix, {}, 15, 24);
  EXPECT_NEAR(lidar.R(0, 0), 0.04, 1e-15);
  VisualFix vf;
  vf.covariance = Eigen::Vector3d(1.0, 4.0, 9.0).asDiagonal();
  const LinearMeasurement vis = make_visual_measurement(L, s, vf, {}, 15, 17);
  EXPECT_NEAR(vis.R(0, 0), 4.0, 1e-12);  // body y (σ² = 4) points east after a 90° yaw
  EXPECT_NEAR(vis.R(1, 1), 1.0, 1e-12);
}

// The odometry's [p; ε] covariance mapped to the fix's [p, v, Euler] rows: the Euler rows by the
// finite-difference Jacobian of Euler(exp(ε) R), the velocity as the pose difference over dt.
TEST(Measurements, LidarFixCovarianceFromOdometryPoseCovariances) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  auto random_pd = [&](int k) {
    Eigen::MatrixXd A(k, k);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) A(i, j) = n(rng);
    return Eigen::MatrixXd(A * A.transpose() + 0.1 * Eigen::MatrixXd::Identity(k, k));
  };
  constexpr double h = 1e-6;
  constexpr double dt = 0.1;
  for (const SO3& R : sample_attitudes()) {
    const Eigen::Matrix<double, 6, 6> S = random_pd(6);
    const Eigen::Matrix3d S_prev = random_pd(3);
    Eigen::Matrix3d J;  // ∂ Euler / ∂ε, numerically
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
      Eigen::Vector3d d = euler_zyx_vector(SO3::exp(e) * R) - euler_zyx_vector(SO3::exp(-e) * R);
      for (int i = 0; i < 3; ++i) d[i] = wrap_angle(d[i]);
      J.col(k) = d / (2 * h);
    }
    const Eigen::Matrix<double, 9, 9> P = lidar_fix_covariance(S, R, S_prev, dt);
    const double tol = 1e-5 * (1.0 + J.norm() * J.norm()) * S.norm();
    EXPECT_LT((P.block<3, 3>(0, 0) - S.block<3, 3>(0, 0)).norm(), 1e-12);
    EXPECT_LT((P.block<3, 3>(6, 6) - J * S.block<3, 3>(3, 3) * J.transpose()).norm(), tol);
    EXPECT_LT((P.block<3, 3>(0, 6) - S.block<3, 3>(0, 3) * J.transpose()).norm(), tol);
    EXPECT_LT((P.block<3, 3>(3, 3) - (S.block<3, 3>(0, 0) + S_prev) / (dt * dt)).norm(), 1e-9);
    EXPECT_LT((P.block<3, 3>(3, 0) - S.block<3, 3>(0, 0) / dt).norm(), 1e-10);
    EXPECT_LT((P.block<3, 3>(3, 6) - S.block<3, 3>(0, 3) * J.transpose() / dt).norm(), tol / dt);
    EXPECT_LT((P - P.transpose()).norm(), 1e-12);
    using Matrix9d = Eigen::Matrix<double, 9, 9>;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix9d>(P).eigenvalues().minCoeff(), 0.0);
    // no previous pose: the velocity is not measured, and not correlated with the rest
    const Matrix9d first = lidar_fix_covariance(S, R, std::nullopt, dt);
    const Eigen::Matrix3d velocity = first.block<3, 3>(3, 3);
    EXPECT_TRUE(velocity.isApprox(Eigen::Matrix3d::Identity() * 100.0, 1e-15));
    const Eigen::Matrix3d v_p = first.block<3, 3>(3, 0);
    const Eigen::Matrix3d v_euler = first.block<3, 3>(3, 6);
    EXPECT_TRUE(v_p.isZero(0.0));
    EXPECT_TRUE(v_euler.isZero(0.0));
  }
}

// Along its degenerate axis the odometry holds its own velocity: v_slide includes that speed.
TEST(Measurements, DegenerateSlideRateIncludesTheOdometrysSpeedAlongTheAxis) {
  const InsLayout L = make_ins_layout(ins::ErrorModelKind::k12);
  LidarErrorConfig config;
  LidarFix fix;
  fix.degenerate = true;
  fix.degenerate_direction = Eigen::Vector3d::UnitX();
  fix.v_nav = Eigen::Vector3d(-0.9, 0.2, 0.0);
  const Eigen::MatrixXd D = degenerate_axes(L, fix);
  EXPECT_NEAR(degenerate_slide_rate(L, fix, D, config), config.degenerate_slide_speed + 0.9, 1e-12);
  ins::InsState s;
  const LinearMeasurement m = make_lidar_measurement(L, s, fix, config, 12, 19);
  const double v = config.degenerate_slide_speed + 0.9;
  EXPECT_NEAR(m.R(2, 2), config.velocity_noise * config.velocity_noise + v * v, 1e-12);  // east velocity row
  EXPECT_NEAR(m.R(3, 3), config.velocity_noise * config.velocity_noise, 1e-12);          // north: unchanged
}

}  // namespace
}  // namespace fednav::fusion
