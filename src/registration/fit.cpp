#include <fednav/registration/fit.hpp>

#include <cmath>

namespace fednav::registration {

CloudFit cloud_fit(const SE3& T_target_source, const std::vector<Eigen::Vector3d>& source, const cloud::KdTree& target,
                   double within) {
  double sum = 0.0;
  std::size_t paired = 0;
  for (const Eigen::Vector3d& p : source) {
    const auto nearest = target.nearest(T_target_source * p);
    if (nearest && nearest->squared_distance < within * within) {
      sum += nearest->squared_distance;
      ++paired;
    }
  }
  CloudFit fit;
  if (paired == 0) return fit;
  fit.rmse = std::sqrt(sum / static_cast<double>(paired));
  fit.fitness = static_cast<double>(paired) / static_cast<double>(source.size());
  return fit;
}

}  // namespace fednav::registration
