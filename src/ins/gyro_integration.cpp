#include <fednav/ins/gyro_integration.hpp>

#include <algorithm>
#include <cmath>

namespace fednav::ins {

std::optional<SO3> integrate_gyro(const std::vector<ImuSample>& imu, Time t0, Time t1, const Eigen::Vector3d& gyro_bias,
                                  double max_gap) {
  if (imu.empty() || !(t1 >= t0) || t0 < imu.front().time || t1 > imu.back().time) return std::nullopt;
  // the sample in force at t0: the last one at or before it
  auto it = std::upper_bound(imu.begin(), imu.end(), t0, [](Time t, const ImuSample& s) { return t < s.time; });
  --it;
  SO3 R;
  Time t = t0;
  while (t < t1) {
    const auto next = std::next(it);
    const Time end = next == imu.end() ? t1 : std::min(t1, next->time);
    if (next != imu.end() && next->time - it->time > max_gap) return std::nullopt;
    R = R * SO3::exp((it->angular_velocity - gyro_bias) * (end - t));
    t = end;
    if (next == imu.end()) break;
    it = next;
  }
  return R;
}

}  // namespace fednav::ins
