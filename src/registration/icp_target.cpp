#include <fednav/registration/icp.hpp>

#include <fednav/cloud/normals.hpp>
#include <fednav/core/error.hpp>

#include <nanoflann.hpp>

#include <string>

namespace fednav::registration {
namespace {

struct PointsAdaptor {
  const std::vector<Eigen::Vector3d>* points;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return points->size(); }
  [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t d) const { return (*points)[i][static_cast<int>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box& /*unused*/) const {
    return false;
  }
};

using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor>, PointsAdaptor,
                                                  3, std::size_t>;

// The nearest point strictly closer than a starting bound: nanoflann prunes every branch beyond
// the current worst distance, so a tight bound skips most of the tree.
class NearestWithin {
 public:
  explicit NearestWithin(double squared_bound) : worst_(squared_bound) {}
  bool addPoint(double squared_distance, std::size_t index) {
    if (squared_distance < worst_) {
      worst_ = squared_distance;
      index_ = index;
      found_ = true;
    }
    return true;
  }
  [[nodiscard]] double worstDist() const { return worst_; }
  [[nodiscard]] bool full() const { return found_; }
  [[nodiscard]] bool found() const { return found_; }
  [[nodiscard]] std::size_t index() const { return index_; }

 private:
  double worst_;
  std::size_t index_ = 0;
  bool found_ = false;
};

}  // namespace

struct IcpTarget::Impl {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
  PointsAdaptor adaptor{&points};
  Index index;
  explicit Impl(std::vector<Eigen::Vector3d> pts)
      : points(std::move(pts)), index(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {
    if (!points.empty()) index.buildIndex();
  }
};

IcpTarget::IcpTarget(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals)
    : impl_(std::make_unique<Impl>(std::move(points))) {
  if (!normals.empty() && normals.size() != impl_->points.size()) {
    throw Error("IcpTarget: " + std::to_string(normals.size()) + " normals for " + std::to_string(impl_->points.size()) +
                " points");
  }
  impl_->normals = std::move(normals);
}

IcpTarget::IcpTarget(const cloud::PointCloud& cloud, int normal_neighbors)
    : impl_(std::make_unique<Impl>(cloud.points)) {
  const auto& pts = impl_->points;
  if (normal_neighbors <= 0 || pts.size() < 3) return;
  const auto k = std::min<std::size_t>(static_cast<std::size_t>(normal_neighbors), pts.size());
  std::vector<std::size_t> indices(k);
  std::vector<double> squared(k);
  impl_->normals.resize(pts.size(), Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    nanoflann::KNNResultSet<double, std::size_t> result(k);
    result.init(indices.data(), squared.data());
    impl_->index.findNeighbors(result, pts[i].data(), nanoflann::SearchParams());
    // Centred on the point for accuracy far from the origin.
    Eigen::Matrix3d sum_outer = Eigen::Matrix3d::Zero();
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t j = 0; j < result.size(); ++j) {
      const Eigen::Vector3d d = pts[indices[j]] - pts[i];
      sum += d;
      sum_outer.noalias() += d * d.transpose();
    }
    Eigen::Vector3d n = cloud::fit_plane(sum_outer, sum, result.size()).normal;
    if (n.dot(-pts[i]) < 0.0) n = -n;  // face the sensor at the origin
    impl_->normals[i] = n;
  }
}

IcpTarget::~IcpTarget() = default;
IcpTarget::IcpTarget(IcpTarget&&) noexcept = default;
IcpTarget& IcpTarget::operator=(IcpTarget&&) noexcept = default;

const std::vector<Eigen::Vector3d>& IcpTarget::points() const { return impl_->points; }
const std::vector<Eigen::Vector3d>& IcpTarget::normals() const { return impl_->normals; }

std::optional<cloud::Neighbor> IcpTarget::nearest_within(const Eigen::Vector3d& query, double max_distance) const {
  if (impl_->points.empty()) return std::nullopt;
  NearestWithin result(max_distance * max_distance);
  impl_->index.findNeighbors(result, query.data(), nanoflann::SearchParams());
  if (!result.found()) return std::nullopt;
  return cloud::Neighbor{result.index(), result.worstDist()};
}

}  // namespace fednav::registration
