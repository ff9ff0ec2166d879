#include <fednav/registration/correspondences.hpp>

#include <fednav/core/error.hpp>

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace fednav::registration {
namespace {

// Rows of a descriptor matrix as a nanoflann data set of run-time dimension.
struct DescriptorAdaptor {
  const features::Descriptors* matrix;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return static_cast<std::size_t>(matrix->rows()); }
  [[nodiscard]] float kdtree_get_pt(std::size_t i, std::size_t d) const {
    return (*matrix)(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d));
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*unused*/) const {
    return false;
  }
};

using DescriptorIndex =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, DescriptorAdaptor, float>,
                                        DescriptorAdaptor, -1, std::size_t>;

// The nearest and second-nearest rows of `index` to `query`: (index, distance) pairs, distance = ∞
// when absent.
struct TwoNearest {
  std::size_t first = 0;
  double d1 = INFINITY;
  double d2 = INFINITY;
};

TwoNearest two_nearest(const DescriptorIndex& index, std::size_t count, const float* query) {
  const std::size_t k = std::min<std::size_t>(2, count);
  std::size_t indices[2] = {0, 0};
  float squared[2] = {0.0F, 0.0F};
  nanoflann::KNNResultSet<float, std::size_t> result(k);
  result.init(indices, squared);
  index.findNeighbors(result, query, nanoflann::SearchParams());
  TwoNearest out;
  if (result.size() >= 1) {
    out.first = indices[0];
    out.d1 = std::sqrt(static_cast<double>(squared[0]));
  }
  if (result.size() >= 2) out.d2 = std::sqrt(static_cast<double>(squared[1]));
  return out;
}

void check_finite(const features::Descriptors& m, const char* name) {
  if (!m.allFinite()) throw Error(std::string("match_descriptors: ") + name + " descriptors have a non-finite value");
}

}  // namespace

std::vector<Correspondence> match_descriptors(const features::Descriptors& source, const features::Descriptors& target,
                                              const MatchConfig& config) {
  if (!(config.ratio > 0.0 && config.ratio <= 1.0)) {
    throw Error("match_descriptors: ratio must be in (0, 1], got " + std::to_string(config.ratio));
  }
  std::vector<Correspondence> matches;
  if (source.rows() == 0 || target.rows() == 0) return matches;
  if (source.cols() != target.cols() || source.cols() == 0) {
    throw Error("match_descriptors: source descriptors have " + std::to_string(source.cols()) + " columns, target " +
                std::to_string(target.cols()));
  }
  check_finite(source, "source");
  check_finite(target, "target");
  const auto n_source = static_cast<std::size_t>(source.rows());
  const auto n_target = static_cast<std::size_t>(target.rows());
  const auto dim = static_cast<DescriptorIndex::Dimension>(source.cols());
  const DescriptorAdaptor target_adaptor{&target};
  DescriptorIndex target_index(dim, target_adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  target_index.buildIndex();
  const DescriptorAdaptor source_adaptor{&source};
  DescriptorIndex source_index(dim, source_adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  if (config.mutual) source_index.buildIndex();

  for (std::size_t i = 0; i < n_source; ++i) {
    const TwoNearest nn = two_nearest(target_index, n_target, source.row(static_cast<Eigen::Index>(i)).data());
    // Ratio test (Lowe 2004): ambiguous matches, where the runner-up is almost as close, are dropped.
    if (config.ratio < 1.0 && !(nn.d1 < config.ratio * nn.d2)) continue;
    if (config.mutual) {
      const TwoNearest back =
          two_nearest(source_index, n_source, target.row(static_cast<Eigen::Index>(nn.first)).data());
      if (back.first != i) continue;
    }
    matches.push_back({i, nn.first, nn.d1});
  }
  if (config.max_matches > 0 && matches.size() > config.max_matches) {
    std::stable_sort(matches.begin(), matches.end(),
                     [](const Correspondence& a, const Correspondence& b) { return a.distance < b.distance; });
    matches.resize(config.max_matches);
    std::sort(matches.begin(), matches.end(),
              [](const Correspondence& a, const Correspondence& b) { return a.source < b.source; });
  }
  return matches;
}

}  // namespace fednav::registration
