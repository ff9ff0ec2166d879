#pragma once
/// @file
/// The federated filter spread over processes, as it was designed to run: each sub-filter with its
/// front end on its own processor, the main filter on another (docs/fusion.md, "The federation
/// over processes"). One FederatedNavigator per process, each with a FederationRole, and two
/// messages between them:
///
///   sub-filter i ──LocalSolution(t, x̂_i, P_i)──► main filter ──FusionReset(t, x̂_g, P_g, β)──► every sub-filter
///
/// - A sub-filter (kSubFilter) runs its own copy of the INS on the same IMU samples and its one
///   sensor's sub-filter. After each update it sends its solution: its INS corrected by its
///   estimate of the common states, and their covariance. It does not fuse and does not feed its
///   estimate back: that is the main filter's answer.
/// - The main filter (kMainFilter) runs the INS too, and holds of every sub-filter only what the
///   fusion needs: its common block, which after each reset is (0, P_g/β_j) and between resets
///   is predicted with Φ and Q/β_j as the sub-filter predicts it. A solution replaces its
///   sub-filter's block; the main filter then fuses, feeds back and sends the reset. The common-
///   state measurements (the non-holonomic constraint, zero-velocity updates, attitude fixes) are
///   its own, followed by a reset as well.
///   When the sub-filter's prior is the main filter's block (every reset applied before the
///   update), the solution replaces the block; in general the main filter adds what the update
///   added, the information of the solution less that of its prior (P⁻¹ − P_prior⁻¹ and
///   P⁻¹x − P_prior⁻¹x_prior), to its block, which also holds the resets the sub-filter had not
///   yet applied: a LiDAR fix and a VO fix at the same instant, each made before the other's reset
///   arrived, are then both counted once.
/// - A sub-filter applies a reset at the IMU sample of its time: its INS is set to the fused
///   solution (the correction δ between its INS and the fused state), its common block to
///   (0, P_g/β_i), its own states (LiDAR drift, VO scale) along their regression on the common ones.
///
/// Delivered at once, this is the single-process navigator's algorithm step for step (the common
/// block's prediction, updates by common-state measurements and resets do not depend on the local
/// states; tests/fusion/federation_test.cpp checks the fused trajectories agree). Over a network a
/// solution reaches the main filter after its INS has moved on: the solution's state is then
/// mechanised forward over the IMU samples since its time, its covariance propagated with their
/// Φ and Q/β_i, and fused at the main filter's current epoch. A reset older than a sub-filter's
/// INS is applied at once the same way. A sub-filter that stops sending (a process killed) is a
/// silent sensor to the main filter: its block is fused as its prior, as in-process during a
/// blackout; one that starts again from a reset takes part again with its next solution.

#include <fednav/core/time.hpp>
#include <fednav/fusion/health_monitor.hpp>
#include <fednav/fusion/sub_filter_kind.hpp>
#include <fednav/ins/ins_state.hpp>

#include <Eigen/Core>

#include <array>
#include <cstdint>

namespace fednav::fusion {

/// What a FederatedNavigator is in a federation.
enum class FederationRole {
  kWhole,       ///< every sub-filter and the main filter in one process (the default)
  kSubFilter,   ///< one sub-filter (the one sensor enabled); the main filter is elsewhere
  kMainFilter,  ///< the main filter; the sub-filters are elsewhere and send LocalSolutions
};

/// A sub-filter's solution after one of its updates.
struct LocalSolution {
  SubFilterKind id = SubFilterKind::kLidar;
  Time time = 0.0;                ///< the update's epoch: the time of an IMU sample
  ins::InsState state;            ///< the sub-filter's INS at `time` corrected by its estimate of the common states
  Eigen::MatrixXd P;              ///< covariance of the common states (InsLayout order)
  ins::InsState prior_state;      ///< the same before the update (its prior at `time`)
  Eigen::MatrixXd prior_P;        ///< and its covariance
  double innovation_ratio = 1.0;  ///< of its health monitor (adaptive main filter)
  double innovation_scale = 1.0;  ///< of its health monitor (hybrid main filter)
  Health health = Health::kNotStarted;  ///< after the update
  std::uint64_t last_reset = 0;         ///< sequence number of the last FusionReset it applied (0: none)
};

/// The main filter's answer after a fusion (or at its start): every sub-filter resets to it.
struct FusionReset {
  std::uint64_t sequence = 0;                    ///< 1 at the start, then one more per fusion
  Time time = 0.0;                               ///< the fusion's epoch: the time of an IMU sample
  ins::InsState state;                           ///< the fused solution at `time` (the main filter's corrected INS)
  Eigen::MatrixXd P;                             ///< its covariance P_g
  std::array<double, kSubFilterCount> beta{};    ///< β_i after the fusion, by index(SubFilterKind)
  std::array<Health, kSubFilterCount> health{};  ///< as the main filter takes each: kHealthy = fused
  bool reset = true;                             ///< resetting modes: P_i = P_g/β_i; otherwise the mean only moves
};

}  // namespace fednav::fusion
