#include <fednav/ins/orientation_error.hpp>

#include <algorithm>
#include <cmath>

namespace fednav::ins {

OrientationError orientation_error(const SO3& estimate, const SO3& truth) {
  Eigen::Quaterniond q = estimate.quaternion() * truth.quaternion().conjugate();  // nav-frame error
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  OrientationError e;
  e.total = 2.0 * std::acos(std::clamp(q.w(), 0.0, 1.0));
  e.heading = 2.0 * std::atan2(std::abs(q.z()), q.w());
  e.inclination = 2.0 * std::acos(std::clamp(std::sqrt(q.w() * q.w() + q.z() * q.z()), 0.0, 1.0));
  return e;
}

OrientationError rms(const std::vector<OrientationError>& errors) {
  OrientationError out;
  if (errors.empty()) return out;
  for (const auto& e : errors) {
    out.total += e.total * e.total;
    out.heading += e.heading * e.heading;
    out.inclination += e.inclination * e.inclination;
  }
  const double n = static_cast<double>(errors.size());
  out.total = std::sqrt(out.total / n);
  out.heading = std::sqrt(out.heading / n);
  out.inclination = std::sqrt(out.inclination / n);
  return out;
}

}  // namespace fednav::ins
