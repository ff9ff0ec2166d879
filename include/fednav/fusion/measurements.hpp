#pragma once
/// @file
/// The linearised measurements of the two sub-filters, written once and used by the sub-filters
/// and by the centralised EKF (which places the same columns at other offsets).
///
/// Sub-filter 1, INS/LiDAR (eqs. 9–13): the LiDAR errors X_L (LiDAR minus truth) are first-order
/// Gauss–Markov states, one per measured component; the measurement is INS minus LiDAR,
///     z = [p_ins − p_L ; v_ins − v_L ; Euler(R_ins) − Euler(R_L)] = [H_INS  −I] [X_INS; X_L] + V,
/// with position and velocity rows E, N (k12: the paper's seven rows) or E, N, U (k15: nine rows),
/// and the attitude rows of attitude_jacobian.hpp.
///
/// Sub-filter 2, INS/VO (eqs. 14–17): the VO velocity is (1 + δk) times the true one, δk = δk_c +
/// δk_m, a random constant plus a first-order Markov part (time constant τ_c). With a body-frame
/// velocity rotated by the INS attitude, R_ins = (I − [φ×]) R_true:
///     z = v_ins − R_ins v_VO ≈ δv − [v×] φ − v δk_c − v δk_m      H = [0 | I | −[v×] | 0 | −v −v]
/// (nav-frame VO velocities drop the [v×] term); rows E, N (k12) or E, N, U (k15).

#include <fednav/fusion/fixes.hpp>
#include <fednav/fusion/state_layout.hpp>
#include <fednav/ins/ins_state.hpp>

#include <Eigen/Core>

#include <vector>

namespace fednav::fusion {

/// z = H x + v, v ~ N(0, R), for an error-state filter.
struct LinearMeasurement {
  Eigen::VectorXd z;
  Eigen::MatrixXd H;
  Eigen::MatrixXd R;
};

/// First-order Gauss–Markov states ẋ = −x/τ + w, stationary standard deviation σ; τ ≤ 0 means a
/// random constant (no driving noise, σ is then its prior standard deviation).
struct GaussMarkovStates {
  std::vector<double> tau;    ///< s
  std::vector<double> sigma;  ///< stationary (or prior) standard deviation
  std::vector<double> initial_sigma;  ///< prior standard deviation at start (empty: `sigma`)
  [[nodiscard]] int size() const { return static_cast<int>(tau.size()); }
  /// Exact discretisation over dt: Φ = e^{−dt/τ}, Q_d = σ² (1 − e^{−2dt/τ}) (diagonals).
  void discretize(double dt, Eigen::VectorXd& phi, Eigen::VectorXd& qd) const;
};

/// What sub-filter 1 does with a fix flagged `degenerate`.
enum class DegeneracyHandling {
  kDrop,     ///< the whole fix is refused and the sub-filter flagged (excluded until it recovers)
  /// the fix is used along the constrained directions: the LiDAR position error X_L may slide along
  /// the degenerate direction (its variance grows by (v_slide T)² over a degenerate spell of length
  /// T) and the velocity rows along it get v_slide² more noise; heading, pitch, roll are kept.
  kInflate,
};

/// LiDAR error model and noise of sub-filter 1.
struct LidarErrorConfig {
  double tau = 120.0;                   ///< s, correlation time of X_L (the paper: 100–150 s)
  double position_drift_sigma = 0.10;   ///< m, stationary σ of the Gauss–Markov position error
  double velocity_drift_sigma = 0.01;   ///< m/s, stationary σ of the velocity error
  double attitude_drift_sigma = 0.01;   ///< rad, stationary σ of the heading/pitch/roll errors
  double position_noise = 0.02;         ///< m, white noise σ when a fix carries no covariance
  double velocity_noise = 0.05;         ///< m/s, white noise σ when a fix carries no covariance
  double attitude_noise = 0.005;        ///< rad, white noise σ when a fix carries no covariance
  /// Prior σ of X_L at start as a fraction of the stationary σ: the odometry starts at the known
  /// initial pose, so its errors start near zero. 1 = stationary prior.
  double initial_fraction = 0.1;
  DegeneracyHandling degenerate_handling = DegeneracyHandling::kInflate;  ///< use of degenerate fixes
  double degenerate_slide_speed = 0.3;  ///< m/s, v_slide: fastest plausible slide of a degenerate registration
};

/// Scale-factor model and noise of sub-filter 2.
struct VisualErrorConfig {
  double scale_constant_sigma = 0.2;  ///< prior σ of the random-constant scale error δk_c
  double scale_markov_sigma = 0.02;   ///< stationary σ of the Markov part δk_m
  double scale_tau = 60.0;            ///< s, τ_c of δk_m
  double velocity_noise = 0.05;       ///< m/s, white noise σ per axis when a fix carries no covariance
};

/// The seven (k12) or nine (k15) Gauss–Markov LiDAR error states.
[[nodiscard]] GaussMarkovStates lidar_error_states(const InsLayout& layout, const LidarErrorConfig& config);
/// The two scale-error states [δk_c, δk_m].
[[nodiscard]] GaussMarkovStates visual_scale_states(const VisualErrorConfig& config);

/// The measurement of eqs. 12–13. The LiDAR error states start at column `local_offset` of an
/// `n_total`-column H. A degenerate fix with DegeneracyHandling::kInflate gets v_slide² more noise on
/// its velocity rows along the degenerate direction (degenerate_axes).
[[nodiscard]] LinearMeasurement make_lidar_measurement(const InsLayout& layout, const ins::InsState& ins,
                                                       const LidarFix& fix, const LidarErrorConfig& config,
                                                       int local_offset, int n_total);

/// The unconstrained directions of a degenerate fix in the measured axes (2 for k12, 3 for k15), as
/// orthonormal columns: the horizontal part of `degenerate_direction`, or every horizontal axis
/// when it is zero.
[[nodiscard]] Eigen::MatrixXd degenerate_axes(const InsLayout& layout, const LidarFix& fix);

/// The measurement of eqs. 16–17. The two scale states start at column `scale_offset`.
[[nodiscard]] LinearMeasurement make_visual_measurement(const InsLayout& layout, const ins::InsState& ins,
                                                        const VisualFix& fix, const VisualErrorConfig& config,
                                                        int scale_offset, int n_total);

}  // namespace fednav::fusion
