#include <fednav/cloud/resolution.hpp>

#include <algorithm>
#include <cmath>

namespace fednav::cloud {

double cloud_resolution(const KdTree& tree, std::size_t stride) {
  if (tree.size() < 2) return 0.0;
  stride = std::max<std::size_t>(stride, 1);
  constexpr std::size_t k = 8;  // enough to step over a few duplicates of the query point
  std::vector<Neighbor> nb;
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < tree.size(); i += stride) {
    tree.knn(tree.points()[i], k, nb);
    for (const Neighbor& n : nb) {
      if (n.squared_distance > 0.0) {
        sum += std::sqrt(n.squared_distance);
        ++count;
        break;
      }
    }
  }
  return count > 0 ? sum / static_cast<double>(count) : 0.0;
}

}  // namespace fednav::cloud
