#include <fednav/registration/icp.hpp>

#include <fednav/cloud/normals.hpp>
#include <fednav/core/error.hpp>

#include <nanoflann.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace fednav::registration {
namespace {

// The tree is built over a single-precision copy of the points: half the memory traffic of
// double, and float distances are exact enough for choosing neighbours (relative error 1e-7).
#ifdef FEDNAV_EXPERIMENT_DOUBLE_TREE
using TreeScalar = double;
#else
using TreeScalar = float;
#endif
using TreeVector = Eigen::Matrix<TreeScalar, 3, 1>;

struct PointsAdaptor {
  const std::vector<TreeVector>* points;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return points->size(); }
  [[nodiscard]] TreeScalar kdtree_get_pt(std::uint32_t i, std::size_t d) const {
    return (*points)[i][static_cast<int>(d)];
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*unused*/) const {
    return false;
  }
};

using Index = nanoflann::KDTreeSingleIndexAdaptor<
    nanoflann::L2_Simple_Adaptor<TreeScalar, PointsAdaptor, TreeScalar, std::uint32_t>, PointsAdaptor, 3,
    std::uint32_t>;

// The nearest point strictly closer than a starting bound: nanoflann prunes every branch beyond
// the current worst distance, so a tight bound skips most of the tree.
class NearestWithin {
 public:
  explicit NearestWithin(TreeScalar squared_bound) : worst_(squared_bound) {}
  bool addPoint(TreeScalar squared_distance, std::uint32_t index) {
    if (squared_distance < worst_) {
      worst_ = squared_distance;
      index_ = index;
      found_ = true;
    }
    return true;
  }
  [[nodiscard]] TreeScalar worstDist() const { return worst_; }
  [[nodiscard]] bool full() const { return found_; }
  [[nodiscard]] bool found() const { return found_; }
  [[nodiscard]] std::uint32_t index() const { return index_; }

 private:
  TreeScalar worst_;
  std::uint32_t index_ = 0;
  bool found_ = false;
};

}  // namespace

// Points per leaf of the tree: small leaves suit bounded single-neighbour queries.
constexpr std::size_t kLeafSize = 8;

struct IcpTarget::Impl {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
  std::vector<TreeVector> points_f;
  PointsAdaptor adaptor{&points_f};
  Index index;
  // k-NN graph: row i holds `degree` nearest other target points of point i (padded with i).
  std::vector<std::uint32_t> graph;
  std::size_t degree = 0;
  // Squared distance of each point's farthest graph neighbour, lowered by more than float
  // rounding: every target point strictly closer than this to point i is in row i.
  std::vector<double> graph_radius2;
  double tree_seconds = 0.0;
  double normals_seconds = 0.0;

  // Greedy descent on the k-NN graph from `hint`: move to the closest neighbour while it is
  // closer to the query. `minimum`: it ended at a local minimum (no graph neighbour of its point
  // closer), not on the step cap.
  struct Descent {
    std::size_t index = 0;
    double squared_distance = 0.0;
    bool minimum = false;
  };
  [[nodiscard]] Descent descend(const Eigen::Vector3d& query, std::size_t hint) const {
    Descent d{hint, (points[hint] - query).squaredNorm(), false};
    for (int step = 0; step < 64 && !d.minimum; ++step) {
      const std::uint32_t* row = graph.data() + d.index * degree;
      std::size_t next = d.index;
      for (std::size_t j = 0; j < degree; ++j) {
        const double d2 = (points[row[j]] - query).squaredNorm();
        if (d2 < d.squared_distance) {
          d.squared_distance = d2;
          next = row[j];
        }
      }
      d.minimum = next == d.index;
      d.index = next;
    }
    return d;
  }

  explicit Impl(std::vector<Eigen::Vector3d> pts)
      : points(std::move(pts)), index(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {
    if (points.size() >= std::numeric_limits<std::uint32_t>::max()) {
      throw Error("IcpTarget: " + std::to_string(points.size()) + " points, at most 2^32 - 2 supported");
    }
    const auto start = std::chrono::steady_clock::now();
    points_f.reserve(points.size());
    for (const Eigen::Vector3d& p : points) points_f.push_back(p.cast<TreeScalar>());
    if (!points.empty()) index.buildIndex();
    tree_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
};

IcpTarget::IcpTarget(std::vector<Eigen::Vector3d> points, std::vector<Eigen::Vector3d> normals)
    : impl_(std::make_unique<Impl>(std::move(points))) {
  if (!normals.empty() && normals.size() != impl_->points.size()) {
    throw Error("IcpTarget: " + std::to_string(normals.size()) + " normals for " +
                std::to_string(impl_->points.size()) + " points");
  }
  impl_->normals = std::move(normals);
}

IcpTarget::IcpTarget(const cloud::PointCloud& cloud, int normal_neighbors)
    : impl_(std::make_unique<Impl>(cloud.points)) {
  const auto& pts = impl_->points;
  if (normal_neighbors <= 0 || pts.size() < 3) return;
  const auto start = std::chrono::steady_clock::now();
  const auto k = std::min<std::size_t>(static_cast<std::size_t>(normal_neighbors), pts.size());
  std::vector<std::uint32_t> indices(k);
  std::vector<TreeScalar> squared(k);
  impl_->normals.resize(pts.size(), Eigen::Vector3d::Zero());
  // The neighbourhoods double as the k-NN graph of the local correspondence search (32-bit rows).
  const bool keep_graph = k >= 2;
  impl_->degree = keep_graph ? k - 1 : 0;
  impl_->graph.assign(pts.size() * impl_->degree, 0);
  // A row holds all k−1 other nearest points only when the cloud has more than k − 1 others.
  if (keep_graph) impl_->graph_radius2.assign(pts.size(), 0.0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    nanoflann::KNNResultSet<TreeScalar, std::uint32_t> result(k);
    result.init(indices.data(), squared.data());
    impl_->index.findNeighbors(result, impl_->points_f[i].data(), nanoflann::SearchParams());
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
    if (keep_graph) {
      std::uint32_t* row = impl_->graph.data() + i * impl_->degree;
      std::size_t filled = 0;
      for (std::size_t j = 0; j < result.size() && filled < impl_->degree; ++j) {
        if (indices[j] != i) row[filled++] = indices[j];
      }
      for (; filled < impl_->degree; ++filled) row[filled] = static_cast<std::uint32_t>(i);
      // The k results hold every point closer than the k-th; the row holds them all but i, or,
      // when a duplicate displaced i from the results, all but the k-th.
      if (result.size() == k && k < pts.size()) {
        const bool self_found =
            std::find(indices.begin(), indices.end(), static_cast<std::uint32_t>(i)) != indices.end();
        impl_->graph_radius2[i] = static_cast<double>(squared[self_found ? k - 1 : k - 2]) * (1.0 - 1e-5);
      }
    }
  }
  impl_->normals_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

IcpTarget::~IcpTarget() = default;
IcpTarget::IcpTarget(IcpTarget&&) noexcept = default;
IcpTarget& IcpTarget::operator=(IcpTarget&&) noexcept = default;

const std::vector<Eigen::Vector3d>& IcpTarget::points() const { return impl_->points; }
const std::vector<Eigen::Vector3d>& IcpTarget::normals() const { return impl_->normals; }
double IcpTarget::tree_seconds() const { return impl_->tree_seconds; }
double IcpTarget::normals_seconds() const { return impl_->normals_seconds; }

bool IcpTarget::has_neighbor_graph() const { return impl_->degree > 0; }

std::optional<cloud::Neighbor> IcpTarget::nearest_near(const Eigen::Vector3d& query, std::size_t hint,
                                                       double max_distance) const {
  const auto& pts = impl_->points;
  if (hint >= pts.size()) throw Error("IcpTarget::nearest_near: hint " + std::to_string(hint) + " out of range");
  if (impl_->degree == 0) return nearest_within(query, max_distance);
  const Impl::Descent d = impl_->descend(query, hint);
  if (!(d.squared_distance < max_distance * max_distance)) return std::nullopt;
  return cloud::Neighbor{d.index, d.squared_distance};
}

std::optional<cloud::Neighbor> IcpTarget::nearest_from(const Eigen::Vector3d& query, std::size_t hint,
                                                       double max_distance) const {
  const auto& pts = impl_->points;
  if (hint >= pts.size()) throw Error("IcpTarget::nearest_from: hint " + std::to_string(hint) + " out of range");
  if (impl_->degree == 0) return nearest_within(query, max_distance);
  const Impl::Descent d = impl_->descend(query, hint);
  const std::size_t best = d.index;
  const double best_d2 = d.squared_distance;
  if (!(best_d2 < max_distance * max_distance)) return nearest_within(query, max_distance);
  const cloud::Neighbor near{best, best_d2};
  // At a local minimum q: any point p closer to the query x than r = ‖x − q‖ has ‖p − q‖ < 2r;
  // when 2r is inside q's graph radius, p would be in q's row, so q is the exact nearest point and
  // the tree need not be searched.
  if (d.minimum && 4.0 * best_d2 < impl_->graph_radius2[best]) return near;
  // Otherwise the tree, bounded by q's distance (a tight bound prunes most of it).
  const double bound = std::sqrt(best_d2) * (1.0 + 1e-9) + 1e-12;
  const std::optional<cloud::Neighbor> exact = nearest_within(query, std::min(max_distance, bound));
  // Near-ties in the float tree can return a point just outside the double bound: keep q then.
  if (!exact || exact->squared_distance > best_d2) return near;
  return exact;
}

std::optional<cloud::Neighbor> IcpTarget::nearest_within(const Eigen::Vector3d& query, double max_distance) const {
  if (impl_->points.empty()) return std::nullopt;
  const TreeVector q = query.cast<TreeScalar>();
  // The float bound is widened by more than float rounding; the double check below is exact.
  NearestWithin result(static_cast<TreeScalar>(max_distance * max_distance * (1.0 + 1e-4) + 1e-8));
  impl_->index.findNeighbors(result, q.data(), nanoflann::SearchParams());
  if (!result.found()) return std::nullopt;
  // The distance in double, from the stored point.
  const double d2 = (impl_->points[result.index()] - query).squaredNorm();
  if (!(d2 < max_distance * max_distance)) return std::nullopt;
  return cloud::Neighbor{result.index(), d2};
}

}  // namespace fednav::registration
