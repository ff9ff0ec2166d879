#include <fednav/core/error.hpp>
#include <fednav/eval/ate.hpp>

namespace fednav::eval {

AteResult compute_ate(const PosePairs& pairs) {
  if (pairs.size() == 0) throw Error("ATE: no matched poses");
  AteResult result;
  result.errors.reserve(pairs.size());
  result.errors_xy.reserve(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Eigen::Vector3d e = pairs.est[i].translation() - pairs.ref[i].translation();
    result.errors.push_back(e.norm());
    result.errors_xy.push_back(e.head<2>().norm());
  }
  result.translation = compute_statistics(result.errors);
  result.horizontal = compute_statistics(result.errors_xy);
  return result;
}

}  // namespace fednav::eval
