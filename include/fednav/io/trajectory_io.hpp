#pragma once
/// @file
/// Trajectory files in the formats evo and rpg_trajectory_evaluation read:
/// - TUM: one pose per line, `t x y z qx qy qz qw` (t in s, Hamilton quaternion, w last);
/// - KITTI: one pose per line, the 3x4 matrix [R | t] row-major (12 numbers), no timestamps: the
///   time comes from a separate times file (one number per line, s) or is the frame index;
/// - EuRoC/ASL ground-truth CSV: `t [ns], p_x, p_y, p_z, q_w, q_x, q_y, q_z, ...` with at least 8
///   columns (extra columns such as velocity and biases are ignored), as evo's
///   `read_euroc_csv_trajectory`.
/// Lines starting with '#' and blank lines are skipped. Every reader throws FileError (missing or
/// empty file) or ParseError naming the file and the line (wrong column count, a non-number, NaN,
/// a timestamp that does not increase, a zero quaternion).
///
/// A `Trajectory` needs strictly increasing times. Real files repeat a timestamp now and then (evo's
/// test data: TUM fr2/desk ground truth once, an EuRoC V1_02 estimate four times), and evo keeps
/// such poses; the `*_poses` readers return the poses in file order and, with
/// TimeOrder::non_decreasing, accept repeated timestamps, so that `fednav eval` matches evo.

#include <fednav/core/trajectory.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace fednav::io {

/// The order the timestamps of a file must have.
enum class TimeOrder {
  increasing,      ///< strictly increasing: a repeated timestamp is a ParseError
  non_decreasing,  ///< repeated timestamps accepted; going back in time is still a ParseError
};

/// Parses TUM text into poses in file order; `source` names it in errors.
[[nodiscard]] std::vector<StampedPose> parse_tum_poses(const std::string& text, const std::string& source,
                                                       TimeOrder order);
/// Reads a TUM file into poses in file order.
[[nodiscard]] std::vector<StampedPose> read_tum_poses(const std::string& path, TimeOrder order);
/// Parses TUM text; `source` names it in errors.
[[nodiscard]] Trajectory parse_tum(const std::string& text, const std::string& source);
/// Reads a TUM file.
[[nodiscard]] Trajectory read_tum(const std::string& path);
/// Writes a TUM file (full double precision). Throws FileError.
void write_tum(const std::string& path, const Trajectory& trajectory);

/// Parses KITTI poses as the 3x4 matrices [R | t] written in the file (the rotation block is
/// checked to be a rotation within 1e-2 but left as written: evo computes on it unchanged).
[[nodiscard]] std::vector<Eigen::Matrix<double, 3, 4>> parse_kitti_matrices(const std::string& text,
                                                                            const std::string& source);
/// Reads a KITTI poses file as matrices.
[[nodiscard]] std::vector<Eigen::Matrix<double, 3, 4>> read_kitti_matrices(const std::string& path);
/// Parses KITTI poses; `times` gives the time of each pose (empty: the frame index 0, 1, 2, ... is the
/// time). Throws when `times` is not empty and its size differs from the number of poses.
[[nodiscard]] Trajectory parse_kitti(const std::string& text, const std::string& source,
                                     const std::vector<Time>& times = {});
/// Reads a KITTI poses file; `times_path` (optional, "" for none) is a times file such as KITTI's
/// `times.txt`.
[[nodiscard]] Trajectory read_kitti(const std::string& path, const std::string& times_path = "");
/// Writes the poses of a trajectory as a KITTI poses file (times are not written). Throws FileError.
void write_kitti(const std::string& path, const Trajectory& trajectory);

/// Parses a times file: one time (s) per data line, strictly increasing.
[[nodiscard]] std::vector<Time> parse_times(const std::string& text, const std::string& source);
/// Reads a times file.
[[nodiscard]] std::vector<Time> read_times(const std::string& path);

/// Parses EuRoC/ASL ground-truth CSV text into poses in file order.
[[nodiscard]] std::vector<StampedPose> parse_euroc_csv_poses(const std::string& text, const std::string& source,
                                                             TimeOrder order);
/// Reads a EuRoC/ASL ground-truth CSV into poses in file order.
[[nodiscard]] std::vector<StampedPose> read_euroc_csv_poses(const std::string& path, TimeOrder order);
/// Parses EuRoC/ASL ground-truth CSV text (≥ 8 columns, timestamp in integer ns).
[[nodiscard]] Trajectory parse_euroc_csv(const std::string& text, const std::string& source);
/// Reads a EuRoC/ASL ground-truth CSV (`state_groundtruth_estimate0/data.csv`, fednav's
/// `groundtruth/data.csv`).
[[nodiscard]] Trajectory read_euroc_csv(const std::string& path);

}  // namespace fednav::io
