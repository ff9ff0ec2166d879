#include <fednav/cloud/kdtree.hpp>

#include <nanoflann.hpp>

#include <utility>

namespace fednav::cloud {
namespace {

struct PointsAdaptor {
  const std::vector<Eigen::Vector3d>* points;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return points->size(); }
  [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return (*points)[i][static_cast<int>(dim)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*unused*/) const {
    return false;
  }
};

using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor>, PointsAdaptor, 3,
                                                  std::size_t>;

}  // namespace

struct KdTree::Impl {
  std::vector<Eigen::Vector3d> points;
  PointsAdaptor adaptor{&points};
  Index index;
  Impl(std::vector<Eigen::Vector3d> pts, int leaf_size)
      : points(std::move(pts)),
        index(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(static_cast<std::size_t>(leaf_size))) {
    if (!points.empty()) index.buildIndex();
  }
};

KdTree::KdTree(std::vector<Eigen::Vector3d> points, int leaf_size)
    : impl_(std::make_unique<Impl>(std::move(points), leaf_size)) {}
KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

std::size_t KdTree::size() const { return impl_->points.size(); }
const std::vector<Eigen::Vector3d>& KdTree::points() const { return impl_->points; }

std::optional<Neighbor> KdTree::nearest(const Eigen::Vector3d& query) const {
  if (impl_->points.empty()) return std::nullopt;
  std::size_t index = 0;
  double squared_distance = 0.0;
  nanoflann::KNNResultSet<double, std::size_t> result(1);
  result.init(&index, &squared_distance);
  impl_->index.findNeighbors(result, query.data(), nanoflann::SearchParams());
  return Neighbor{index, squared_distance};
}

void KdTree::knn(const Eigen::Vector3d& query, std::size_t k, std::vector<Neighbor>& out) const {
  out.clear();
  if (impl_->points.empty() || k == 0) return;
  k = std::min(k, impl_->points.size());
  std::vector<std::size_t> indices(k);
  std::vector<double> squared(k);
  nanoflann::KNNResultSet<double, std::size_t> result(k);
  result.init(indices.data(), squared.data());
  impl_->index.findNeighbors(result, query.data(), nanoflann::SearchParams());
  const std::size_t found = result.size();
  out.reserve(found);
  for (std::size_t i = 0; i < found; ++i) out.push_back({indices[i], squared[i]});
}

void KdTree::radius(const Eigen::Vector3d& query, double radius, std::vector<Neighbor>& out, bool sorted) const {
  out.clear();
  if (impl_->points.empty() || !(radius > 0.0)) return;
  std::vector<std::pair<std::size_t, double>> matches;
  nanoflann::SearchParams params;
  params.sorted = sorted;
  impl_->index.radiusSearch(query.data(), radius * radius, matches, params);
  out.reserve(matches.size());
  for (const auto& [index, squared] : matches) out.push_back({index, squared});
}

}  // namespace fednav::cloud
