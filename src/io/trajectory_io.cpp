#include <fednav/core/error.hpp>
#include <fednav/io/text_table.hpp>
#include <fednav/io/trajectory_io.hpp>

#include "io/pose_rows.hpp"

#include <fmt/format.h>

#include <fstream>

namespace fednav::io {
namespace {

/// Poses read with TimeOrder::increasing, as a Trajectory. Every check Trajectory makes (finite,
/// increasing) has been made with the file and line named, so push_back cannot refuse.
Trajectory to_trajectory(const std::vector<StampedPose>& poses) {
  Trajectory trajectory;
  for (const StampedPose& pose : poses) trajectory.push_back(pose);
  return trajectory;
}

/// A pose whose every number is finite (the table parser has rejected NaN/inf fields already, but
/// normalising a quaternion can overflow).
SE3 finite_pose(const SE3& pose, const std::string& source, std::size_t line) {
  if (!pose.translation().allFinite() || !pose.rotation().quaternion().coeffs().allFinite()) {
    throw ParseError(source, line, "pose is not finite");
  }
  return pose;
}

/// A KITTI 3x4 block must hold a rotation: R^T R = I and det R = +1 within the precision such files
/// are written with (KITTI's ground truth has 7 significant digits).
Eigen::Matrix<double, 3, 4> kitti_matrix(const std::vector<double>& v, const std::string& source, std::size_t line) {
  Eigen::Matrix<double, 3, 4> T;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) T(r, c) = v[static_cast<std::size_t>(4 * r + c)];
  }
  const Eigen::Matrix3d R = T.leftCols<3>();
  const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orthogonality < 1e-2) || !(R.determinant() > 0.0)) {
    throw ParseError(source, line,
                     "the 3x3 block is not a rotation matrix (|R^T R - I| = " + std::to_string(orthogonality) +
                         ", det = " + std::to_string(R.determinant()) + ")");
  }
  return T;
}

std::ofstream open_for_writing(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw FileError(path, "cannot open file for writing");
  return out;
}

}  // namespace

std::vector<StampedPose> parse_tum_poses(const std::string& text, const std::string& source, TimeOrder order) {
  const std::vector<TableRow> rows = parse_numeric_table(text, source);
  detail::require_rows(rows, source, "poses");
  std::vector<StampedPose> poses;
  poses.reserve(rows.size());
  for (const TableRow& row : rows) {
    detail::require_columns(row, 8, source, "t x y z qx qy qz qw");
    const std::vector<double>& v = row.values;
    detail::require_increasing(v[0], poses.empty() ? 0.0 : poses.back().time, poses.empty(), source, row.line,
                               order == TimeOrder::non_decreasing);
    const Eigen::Quaterniond q = detail::unit_quaternion(v[7], v[4], v[5], v[6], source, row.line);
    poses.push_back({v[0], finite_pose(SE3(SO3(q), Eigen::Vector3d(v[1], v[2], v[3])), source, row.line)});
  }
  return poses;
}

std::vector<StampedPose> read_tum_poses(const std::string& path, TimeOrder order) {
  return parse_tum_poses(read_text_file(path), path, order);
}

Trajectory parse_tum(const std::string& text, const std::string& source) {
  return to_trajectory(parse_tum_poses(text, source, TimeOrder::increasing));
}

Trajectory read_tum(const std::string& path) { return parse_tum(read_text_file(path), path); }

void write_tum(const std::string& path, const Trajectory& trajectory) {
  std::ofstream out = open_for_writing(path);
  out << "# timestamp tx ty tz qx qy qz qw\n";
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const Eigen::Vector3d& p = trajectory.pose(i).translation();
    const Eigen::Quaterniond& q = trajectory.pose(i).rotation().quaternion();
    out << fmt::format("{} {} {} {} {} {} {} {}\n", trajectory.time(i), p.x(), p.y(), p.z(), q.x(), q.y(), q.z(),
                       q.w());
  }
  if (!out) throw FileError(path, "write error");
}

std::vector<Time> parse_times(const std::string& text, const std::string& source) {
  const std::vector<TableRow> rows = parse_numeric_table(text, source);
  detail::require_rows(rows, source, "times");
  std::vector<Time> times;
  times.reserve(rows.size());
  for (const TableRow& row : rows) {
    detail::require_columns(row, 1, source, "t");
    detail::require_increasing(row.values[0], times.empty() ? 0.0 : times.back(), times.empty(), source, row.line);
    times.push_back(row.values[0]);
  }
  return times;
}

std::vector<Time> read_times(const std::string& path) { return parse_times(read_text_file(path), path); }

std::vector<Eigen::Matrix<double, 3, 4>> parse_kitti_matrices(const std::string& text, const std::string& source) {
  const std::vector<TableRow> rows = parse_numeric_table(text, source);
  detail::require_rows(rows, source, "poses");
  std::vector<Eigen::Matrix<double, 3, 4>> matrices;
  matrices.reserve(rows.size());
  for (const TableRow& row : rows) {
    detail::require_columns(row, 12, source, "3x4 matrix [R | t], row-major");
    matrices.push_back(kitti_matrix(row.values, source, row.line));
  }
  return matrices;
}

std::vector<Eigen::Matrix<double, 3, 4>> read_kitti_matrices(const std::string& path) {
  return parse_kitti_matrices(read_text_file(path), path);
}

Trajectory parse_kitti(const std::string& text, const std::string& source, const std::vector<Time>& times) {
  const std::vector<Eigen::Matrix<double, 3, 4>> matrices = parse_kitti_matrices(text, source);
  if (!times.empty() && times.size() != matrices.size()) {
    throw FileError(source, std::to_string(matrices.size()) + " poses but " + std::to_string(times.size()) +
                                " times in the times file");
  }
  Trajectory trajectory;
  for (std::size_t k = 0; k < matrices.size(); ++k) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topRows<3>() = matrices[k];
    trajectory.push_back(times.empty() ? static_cast<Time>(k) : times[k], SE3(T));
  }
  return trajectory;
}

Trajectory read_kitti(const std::string& path, const std::string& times_path) {
  const std::vector<Time> times = times_path.empty() ? std::vector<Time>{} : read_times(times_path);
  return parse_kitti(read_text_file(path), path, times);
}

void write_kitti(const std::string& path, const Trajectory& trajectory) {
  std::ofstream out = open_for_writing(path);
  for (const SE3& pose : trajectory.poses()) {
    const Eigen::Matrix<double, 3, 4> M = pose.matrix3x4();
    out << fmt::format("{} {} {} {} {} {} {} {} {} {} {} {}\n", M(0, 0), M(0, 1), M(0, 2), M(0, 3), M(1, 0), M(1, 1),
                       M(1, 2), M(1, 3), M(2, 0), M(2, 1), M(2, 2), M(2, 3));
  }
  if (!out) throw FileError(path, "write error");
}

std::vector<StampedPose> parse_euroc_csv_poses(const std::string& text, const std::string& source, TimeOrder order) {
  const std::vector<TableRow> rows = parse_numeric_table(text, source);
  detail::require_rows(rows, source, "poses");
  std::vector<StampedPose> poses;
  poses.reserve(rows.size());
  for (const TableRow& row : rows) {
    detail::require_min_columns(row, rows.front(), 8, source, "t [ns], p_x, p_y, p_z, q_w, q_x, q_y, q_z, ...");
    // Compared in seconds: two nanosecond stamps closer than a double's resolution are one time.
    const Time t = detail::nanosecond_time(row, source);
    detail::require_increasing(t, poses.empty() ? 0.0 : poses.back().time, poses.empty(), source, row.line,
                               order == TimeOrder::non_decreasing);
    const std::vector<double>& v = row.values;
    const Eigen::Quaterniond q = detail::unit_quaternion(v[4], v[5], v[6], v[7], source, row.line);
    poses.push_back({t, finite_pose(SE3(SO3(q), Eigen::Vector3d(v[1], v[2], v[3])), source, row.line)});
  }
  return poses;
}

std::vector<StampedPose> read_euroc_csv_poses(const std::string& path, TimeOrder order) {
  return parse_euroc_csv_poses(read_text_file(path), path, order);
}

Trajectory parse_euroc_csv(const std::string& text, const std::string& source) {
  return to_trajectory(parse_euroc_csv_poses(text, source, TimeOrder::increasing));
}

Trajectory read_euroc_csv(const std::string& path) { return parse_euroc_csv(read_text_file(path), path); }

}  // namespace fednav::io
