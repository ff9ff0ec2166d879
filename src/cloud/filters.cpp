#include <fednav/cloud/filters.hpp>
#include <fednav/cloud/kdtree.hpp>
#include <fednav/core/error.hpp>

#include <cmath>
#include <string>

namespace fednav::cloud {
namespace {

template <class Keep>
PointCloud keep_if(const PointCloud& cloud, Keep keep) {
  std::vector<std::size_t> kept;
  kept.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (keep(cloud.points[i])) kept.push_back(i);
  }
  return select(cloud, kept);
}

}  // namespace

PointCloud remove_non_finite(const PointCloud& cloud) {
  return keep_if(cloud, [](const Eigen::Vector3d& p) { return p.allFinite(); });
}

PointCloud range_filter(const PointCloud& cloud, double min_range, double max_range, const Eigen::Vector3d& origin) {
  if (!(min_range <= max_range)) {
    throw Error("range_filter: min range " + std::to_string(min_range) + " m exceeds max range " +
                std::to_string(max_range) + " m");
  }
  const double lo = min_range * min_range;
  const double hi = max_range * max_range;
  return keep_if(cloud, [&](const Eigen::Vector3d& p) {
    const double d2 = (p - origin).squaredNorm();
    return d2 >= lo && d2 <= hi;
  });
}

PointCloud box_filter(const PointCloud& cloud, const Eigen::AlignedBox3d& box, bool keep_inside) {
  return keep_if(cloud, [&](const Eigen::Vector3d& p) { return p.allFinite() && box.contains(p) == keep_inside; });
}

std::vector<std::size_t> statistical_inliers(const PointCloud& cloud, const OutlierConfig& config) {
  if (config.k < 1) throw Error("statistical_inliers: k must be at least 1, got " + std::to_string(config.k));
  std::vector<std::size_t> finite;
  std::vector<Eigen::Vector3d> pts;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.points[i].allFinite()) {
      finite.push_back(i);
      pts.push_back(cloud.points[i]);
    }
  }
  if (pts.size() < 2) return finite;
  const KdTree tree(pts);
  std::vector<double> mean_distance(pts.size(), 0.0);
  std::vector<Neighbor> nb;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    tree.knn(pts[i], static_cast<std::size_t>(config.k) + 1, nb);
    double sum = 0.0;
    for (std::size_t j = 1; j < nb.size(); ++j) sum += std::sqrt(nb[j].squared_distance);
    mean_distance[i] = sum / static_cast<double>(nb.size() - 1);
  }
  double mean = 0.0;
  for (double d : mean_distance) mean += d;
  mean /= static_cast<double>(pts.size());
  double var = 0.0;
  for (double d : mean_distance) var += (d - mean) * (d - mean);
  const double stddev = std::sqrt(var / static_cast<double>(pts.size() - 1));
  const double threshold = mean + config.std_ratio * stddev;
  std::vector<std::size_t> inliers;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (mean_distance[i] <= threshold) inliers.push_back(finite[i]);
  }
  return inliers;
}

PointCloud statistical_outlier_filter(const PointCloud& cloud, const OutlierConfig& config) {
  return select(cloud, statistical_inliers(cloud, config));
}

}  // namespace fednav::cloud
