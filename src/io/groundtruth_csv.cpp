#include <fednav/core/error.hpp>
#include <fednav/io/groundtruth_csv.hpp>
#include <fednav/io/text_table.hpp>

#include "io/csv_rows.hpp"
#include "io/pose_rows.hpp"

#include <fmt/format.h>

#include <fstream>

namespace fednav::io {

namespace detail {

NavState GroundtruthRows::operator()(const TableRow& row, const std::string& source) {
  if (!first_) {
    first_ = row;
    first_->first = {};
  }
  require_min_columns(row, *first_, 11, source, "t [ns], p_x, p_y, p_z, q_w, q_x, q_y, q_z, v_x, v_y, v_z, ...");
  NavState state;
  state.time = nanosecond_time(row, source);
  require_increasing(state.time, previous_, row.line == first_->line, source, row.line);
  previous_ = state.time;
  const std::vector<double>& v = row.values;
  const Eigen::Quaterniond q = unit_quaternion(v[4], v[5], v[6], v[7], source, row.line);
  state.T_world_body = SE3(SO3(q), Eigen::Vector3d(v[1], v[2], v[3]));
  state.v_world = Eigen::Vector3d(v[8], v[9], v[10]);
  return state;
}

}  // namespace detail

namespace {
constexpr const char* kNoStates = "no ground-truth states (empty file or only comments)";
}  // namespace

std::vector<NavState> parse_groundtruth_csv(const std::string& text, const std::string& source) {
  const std::vector<TableRow> rows = parse_numeric_table(text, source);
  if (rows.empty()) throw FileError(source, kNoStates);
  std::vector<NavState> states;
  states.reserve(rows.size());
  detail::GroundtruthRows convert;
  for (const TableRow& row : rows) states.push_back(convert(row, source));
  return states;
}

std::vector<NavState> read_groundtruth_csv(const std::string& path) {
  return parse_groundtruth_csv(read_text_file(path), path);
}

SampleSeries<NavState> open_groundtruth_csv(const std::string& path) {
  return detail::csv_series<NavState, detail::GroundtruthRows>(path, kNoStates);
}

void write_groundtruth_csv(const std::string& path, const std::vector<NavState>& states) {
  std::ofstream out(path);
  if (!out) throw FileError(path, "cannot open file for writing");
  out << "#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z,v_x,v_y,v_z\n";
  for (const NavState& s : states) {
    const Eigen::Vector3d& p = s.T_world_body.translation();
    const Eigen::Quaterniond& q = s.T_world_body.rotation().quaternion();
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", to_nanoseconds(s.time), p.x(), p.y(), p.z(), q.w(), q.x(),
                       q.y(), q.z(), s.v_world.x(), s.v_world.y(), s.v_world.z());
  }
  if (!out) throw FileError(path, "write error");
}

}  // namespace fednav::io
