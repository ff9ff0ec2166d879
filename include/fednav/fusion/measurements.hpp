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
///
/// Sub-filter 3, INS/wheel odometry (docs/fusion.md, "Wheel odometry"): the odometer measures the
/// body velocity up to a scale error δs and a mounting-yaw error δψ_m about its up axis u (body
/// axes), v_odo = (1 + δs) Exp(−δψ_m u) v_b, both random constants. In nav axes, with u_n = R_ins u:
///     z = v_ins − R_ins v_odo ≈ δv − [v×] φ − v δs + (u_n × v) δψ_m
///     H = [0 | I | −[v×] | 0 | −v  u_n × v]
/// rows E, N (k12) or E, N, U (k15): the odometer's zero sideways and vertical speeds are measured
/// with its forward speed (the non-holonomic constraint, with the message's covariance).
///
/// Sub-filter 4, INS/GNSS (docs/fusion.md, "GNSS position fixes"): the fix is the antenna position
/// plus a Gauss–Markov bias b (multipath, atmosphere, the first fix's error that placed the frame)
/// and a residual frame yaw δα between the receiver's ENU frame and the navigation frame, a random
/// constant. With the lever arm l (body axes), R_ins l = R l + [(R l)×] φ:
///     z = p_ins + R_ins l − p_gnss ≈ δp + [(R l)×] φ − b − δα [ẑ×] d
///     H = [I | 0 | [(R l)×] | 0 | −I  −[ẑ×] d]
/// d the fix's position from the point the frames were tied at; rows E, N, and U with
/// GnssAxes::kAll and the 15-state model.
///
/// The IMU's own attitude (an AHRS's orientation, add_attitude): R_ins = Exp(−φ) R_true, so
///     z = −Log(R_ins R_imuᵀ) = φ + v,   H = [0 | 0 | I | 0].

#include <fednav/fusion/fixes.hpp>
#include <fednav/fusion/state_layout.hpp>
#include <fednav/ins/ins_state.hpp>

#include <Eigen/Core>

#include <optional>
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
  std::vector<double> tau;            ///< s
  std::vector<double> sigma;          ///< stationary (or prior) standard deviation
  std::vector<double> initial_sigma;  ///< prior standard deviation at start (empty: `sigma`)
  [[nodiscard]] int size() const { return static_cast<int>(tau.size()); }
  /// Exact discretisation over dt: Φ = e^{−dt/τ}, Q_d = σ² (1 − e^{−2dt/τ}) (diagonals).
  void discretize(double dt, Eigen::VectorXd& phi, Eigen::VectorXd& qd) const;
};

/// What sub-filter 1 does with a fix flagged `degenerate`.
enum class DegeneracyHandling {
  /// the whole fix is refused and the sub-filter flagged (excluded until it recovers); X_L's position
  /// uncertainty still grows along the degenerate direction as with kInflate (the odometry slides)
  kDrop,
  /// the fix is used along the constrained directions: the LiDAR position error X_L may slide along
  /// the degenerate direction (its standard deviation grows by v_slide per second of a degenerate
  /// spell) and the velocity rows along it get v_slide² more noise; heading, pitch, roll are kept.
  /// v_slide (degenerate_slide_rate) is the configured speed plus the odometry's own speed along
  /// the direction: there it holds its constant-velocity guess, which the robot need not follow.
  kInflate,
};

/// How the LiDAR odometry's errors X_L grow between fixes (sub-filter 1 and the centralised EKF).
enum class LidarDriftModel {
  /// the paper's (eqs. 9–11): every component of X_L a first-order Gauss–Markov state in time,
  /// F_L = −I/τ (tau, *_drift_sigma)
  kTimeGaussMarkov,
  /// a drifting odometry (docs/fusion.md, "Distance-driven LiDAR drift"): heading and position
  /// random walks per √m of distance travelled (heading_walk, position_walk), the position error
  /// fed by the heading error through the kinematics, δṗ_L = [ẑ×] v δψ_L, and the velocity error
  /// the velocity seen through the heading error, δv_L = [ẑ×] v δψ_L + a white residual
  /// (velocity_drift_sigma). Standing still, nothing drifts. Pitch and roll stay Gauss–Markov in
  /// time (tau, attitude_drift_sigma).
  kDistanceWalk,
};

/// LiDAR error model and noise of sub-filter 1.
struct LidarErrorConfig {
  LidarDriftModel drift_model = LidarDriftModel::kTimeGaussMarkov;  ///< default: the paper's
  double tau = 120.0;  ///< s, correlation time of X_L (the paper: 100–150 s)
  /// m, stationary σ of the Gauss–Markov position error (kDistanceWalk: only its prior, below)
  double position_drift_sigma = 0.10;
  /// m/s, stationary σ of the velocity error (kDistanceWalk: σ of the velocity error beyond the
  /// heading term, white at every epoch; > 0)
  double velocity_drift_sigma = 0.01;
  /// rad, stationary σ of the heading/pitch/roll errors (kDistanceWalk: of pitch and roll; the
  /// heading's is only its prior)
  double attitude_drift_sigma = 0.01;
  double position_walk = 0.05;   ///< m/√m, kDistanceWalk: position random walk per √(distance), per axis
  double heading_walk = 0.0015;  ///< rad/√m, kDistanceWalk: heading random walk per √(distance)
  /// s, kDistanceWalk: an optional Gauss–Markov decay of δp_L and δψ_L on top of the walks
  /// (e^{−Δt/τ}); ≤ 0 = none, the odometry keeps its error (the default)
  double distance_tau = 0.0;
  double position_noise = 0.02;   ///< m, white noise σ when a fix carries no covariance
  double velocity_noise = 0.05;   ///< m/s, white noise σ when a fix carries no covariance
  double attitude_noise = 0.005;  ///< rad, white noise σ when a fix carries no covariance
  /// Prior σ of X_L at start as a fraction of the stationary σ: the odometry starts at the known
  /// initial pose, so its errors start near zero. 1 = stationary prior.
  double initial_fraction = 0.1;
  DegeneracyHandling degenerate_handling = DegeneracyHandling::kInflate;  ///< use of degenerate fixes
  /// m/s, fastest plausible slide of a degenerate registration beyond its own speed along the
  /// degenerate direction (degenerate_slide_rate)
  double degenerate_slide_speed = 0.3;
};

/// Scale-factor model and noise of sub-filter 2.
struct VisualErrorConfig {
  double scale_constant_sigma = 0.2;  ///< prior σ of the random-constant scale error δk_c
  double scale_markov_sigma = 0.02;   ///< stationary σ of the Markov part δk_m
  double scale_tau = 60.0;            ///< s, τ_c of δk_m
  double velocity_noise = 0.05;       ///< m/s, white noise σ per axis when a fix carries no covariance
  /// Scale test, before each update: a VO whose speed is off the INS's by more than a factor r
  /// (median |v_VO| / |v_INS| over the last scale_test_window fixes made above
  /// scale_test_min_speed) has failed — a monocular scale collapse, not a drift the Markov state
  /// models, and one the χ² test cannot see once the scale prior is wide. Its fixes are treated as
  /// flagged, and its scale states restart from their prior. ≤ 1 → no test.
  double max_scale_ratio = 3.0;
  int scale_test_window = 10;          ///< fixes in the median (≥ 1)
  double scale_test_min_speed = 0.15;  ///< m/s; slower fixes say little about the scale
};

/// When the odometer's calibration errors (scale δs, mounting yaw δψ_m) are estimated.
enum class OdometerCalibration {
  /// only while an absolute sensor (GNSS or LiDAR) runs beside the odometry; otherwise both are
  /// held at 0 (prior σ 1e-6). With the odometry as the only velocity source, δψ_m is not
  /// observable (a heading error of the velocity has no other witness) and δs only through the
  /// accelerometer's integral: a ground robot's accelerations (a few 0.1 m/s², drowned in
  /// vibration and in the leak of gravity through tilt errors) then calibrate the odometer
  /// against the IMU's errors (docs/fusion.md, "Wheel odometry")
  kWithAbsoluteAiding,
  kEstimated,  ///< always, from whatever observes them
  kFixed,      ///< never: the odometer's calibration is taken as exact
};

/// Error model and noise of sub-filter 3 (INS / wheel odometry).
struct OdometryErrorConfig {
  OdometerCalibration calibration = OdometerCalibration::kWithAbsoluteAiding;  ///< when δs and δψ_m are estimated
  /// prior σ of the odometer's scale error δs, a random constant (wheel radius, tyre pressure)
  double scale_sigma = 0.02;
  /// rad, prior σ of the mounting-yaw error δψ_m about the odometry frame's up axis, a random
  /// constant (the calibrated mounting is applied before the fix reaches the filter)
  double mounting_yaw_sigma = 0.01;
  double velocity_noise = 0.05;  ///< m/s, white noise σ per axis when a fix carries no covariance
};

/// The rows a GNSS fix measures.
enum class GnssAxes {
  kHorizontal,  ///< east and north: consumer receivers' altitude wanders by metres
  kAll,         ///< east, north and up (the 15-state model only; k12 has no vertical channel)
};

/// Error model and noise of sub-filter 4 (INS / GNSS position fixes).
struct GnssErrorConfig {
  GnssAxes axes = GnssAxes::kHorizontal;  ///< measured rows
  double bias_sigma = 0.5;                ///< m, stationary σ of the horizontal Gauss–Markov bias
  double bias_vertical_sigma = 2.0;       ///< m, of the vertical bias (GnssAxes::kAll)
  double bias_tau = 300.0;                ///< s, correlation time of the bias (> 0)
  /// rad, prior σ of the residual yaw δα between the receiver's ENU frame and the navigation frame
  /// after the pipeline's alignment (a random constant)
  double frame_yaw_sigma = 0.05;
  double position_noise = 2.0;  ///< m, white noise σ per axis when a fix carries no covariance
};

/// The two odometry error states [δs, δψ_m], random constants; held (σ 1e-6) unless
/// OdometerCalibration says they are estimated (`absolute_aiding`: a GNSS or LiDAR sub-filter runs).
[[nodiscard]] GaussMarkovStates odometry_error_states(const OdometryErrorConfig& config, bool absolute_aiding);
/// The measured axes of a GNSS fix: 2 (east, north) or 3.
[[nodiscard]] int gnss_axes(const InsLayout& layout, const GnssErrorConfig& config);
/// The GNSS error states [b (gnss_axes), δα].
[[nodiscard]] GaussMarkovStates gnss_error_states(const InsLayout& layout, const GnssErrorConfig& config);

/// The seven (k12) or nine (k15) Gauss–Markov LiDAR error states.
[[nodiscard]] GaussMarkovStates lidar_error_states(const InsLayout& layout, const LidarErrorConfig& config);

/// Φ and Q_d of a block of local states over one step.
struct LocalTransition {
  Eigen::MatrixXd Phi;
  Eigen::MatrixXd Q;
};

/// The transition of X_L = [δp, δv, δψ, δθ, δγ] over an epoch of dt s in which the INS moved by
/// `displacement` (nav, ∫ v dt) over `distance` m (∫ |v| dt), ending at velocity `v_nav`.
/// kTimeGaussMarkov: the diagonal of lidar_error_states (neither motion input is used).
/// kDistanceWalk, with a = e^{−Δt/τ_d} (1 without distance_tau), K = [ẑ×] Δp, J = [ẑ×] v_nav
/// (rows of the measured axes), q_ψ = σ_ψ² Δs, q_p = σ_p² Δs:
///     δψ' = a δψ + w_ψ,                      Var w_ψ = q_ψ
///     δp' = a δp + K δψ + w_p + K w_ψ / 2,   Var w_p = q_p I   (K w_ψ/2, K Kᵀ q_ψ/3: the heading
///                                                               walk inside the step)
///     δv' = J δψ' + r,                        Var r = velocity_drift_sigma² I
/// pitch and roll as in kTimeGaussMarkov.
[[nodiscard]] LocalTransition lidar_error_transition(const InsLayout& layout, const LidarErrorConfig& config,
                                                     const Eigen::Vector3d& displacement, double distance,
                                                     const Eigen::Vector3d& v_nav, double dt);
/// The two scale-error states [δk_c, δk_m].
[[nodiscard]] GaussMarkovStates visual_scale_states(const VisualErrorConfig& config);

/// The measurement of eqs. 12–13. The LiDAR error states start at column `local_offset` of an
/// `n_total`-column H. A degenerate fix with DegeneracyHandling::kInflate gets v_slide² more noise on
/// its velocity rows along the degenerate direction (degenerate_axes, degenerate_slide_rate). The
/// fix's covariance, when given, is used for the measured rows (configured noise otherwise).
[[nodiscard]] LinearMeasurement make_lidar_measurement(const InsLayout& layout, const ins::InsState& ins,
                                                       const LidarFix& fix, const LidarErrorConfig& config,
                                                       int local_offset, int n_total);

/// The 9x9 LidarFix::covariance, [p, v, yaw, pitch, roll], of a pose-differencing odometry (scan-
/// to-map LiDAR odometry) from its 6x6 pose covariance [p; ε] (nav axes, rotation error on the
/// left: R' = exp([ε×]) R) at this result and the 3x3 position covariance of its previous result,
/// `dt` s before. The Euler rows are J ε with J = ∂(ψ, θ, γ)/∂ε at R_nav_body (attitude_jacobian.
/// hpp). The odometry's velocity is its pose difference over dt, so its error is (δp_k − δp_{k−1})
/// / dt with the two results' errors taken as independent: Σ_v = (Σ_p,k + Σ_p,k−1) / dt², and
/// Σ_vp = Σ_p,k / dt, Σ_vε = Σ_pε,k / dt. Along a direction the registration could not fix (held
/// at its guess with a large σ) the velocity is then as uncertain as the position. Without a
/// previous result (or dt ≤ 0) the velocity is unmeasured: σ = 10 m/s, uncorrelated.
[[nodiscard]] Eigen::Matrix<double, 9, 9> lidar_fix_covariance(
    const Eigen::Matrix<double, 6, 6>& pose_covariance, const SO3& R_nav_body,
    const std::optional<Eigen::Matrix3d>& previous_position_covariance, double dt);

/// The unconstrained directions of a degenerate fix in the measured axes (2 for k12, 3 for k15), as
/// orthonormal columns: the horizontal part of `degenerate_direction`, or every horizontal axis
/// when it is zero.
[[nodiscard]] Eigen::MatrixXd degenerate_axes(const InsLayout& layout, const LidarFix& fix);

/// v_slide of a degenerate fix (m/s): the configured degenerate_slide_speed plus the norm of the
/// fix's velocity along its degenerate axes (`D`, from degenerate_axes). Along them the odometry
/// holds its constant-velocity guess: when the robot slows down or stops (a corridor's end of a
/// run) the slide relative to the truth is that whole speed.
[[nodiscard]] double degenerate_slide_rate(const InsLayout& layout, const LidarFix& fix, const Eigen::MatrixXd& D,
                                           const LidarErrorConfig& config);

/// The measurement of eqs. 16–17. The two scale states start at column `scale_offset`.
[[nodiscard]] LinearMeasurement make_visual_measurement(const InsLayout& layout, const ins::InsState& ins,
                                                        const VisualFix& fix, const VisualErrorConfig& config,
                                                        int scale_offset, int n_total);

/// The wheel-odometry measurement (sub-filter 3, above). Its two states start at column
/// `odometry_offset`. The fix's body-axis covariance, when given, is turned into nav axes.
[[nodiscard]] LinearMeasurement make_odometry_measurement(const InsLayout& layout, const ins::InsState& ins,
                                                          const OdometryFix& fix, const OdometryErrorConfig& config,
                                                          int odometry_offset, int n_total);

/// The GNSS position measurement (sub-filter 4, above). Its states start at `gnss_offset`.
[[nodiscard]] LinearMeasurement make_gnss_measurement(const InsLayout& layout, const ins::InsState& ins,
                                                      const GnssPositionFix& fix, const GnssErrorConfig& config,
                                                      int gnss_offset, int n_total);

/// The attitude measurement of the IMU's own orientation (above), σ `sigma` rad per axis when the
/// fix carries no covariance.
[[nodiscard]] LinearMeasurement make_attitude_measurement(const InsLayout& layout, const ins::InsState& ins,
                                                          const AttitudeFix& fix, double sigma, int n_total);

}  // namespace fednav::fusion
