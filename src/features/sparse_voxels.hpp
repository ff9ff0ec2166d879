#pragma once
// Internal to the features module: the occupied voxels of a cloud, found by hashing, grouped in
// 8x8x8 blocks for neighbourhood queries. Memory is proportional to the number of points, never
// to the cloud's extent.

#include <fednav/cloud/point_cloud.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fednav::features::detail {

/// Open-addressing hash map from a packed 63-bit key to an index (linear probing).
class FlatIndex {
 public:
  void reserve(std::size_t n);
  /// Index stored for `key`, or inserts `value` and returns it.
  std::uint32_t find_or_insert(std::uint64_t key, std::uint32_t value);
  /// Index of `key`, or -1.
  [[nodiscard]] std::int64_t find(std::uint64_t key) const;

 private:
  static constexpr std::uint64_t empty = ~std::uint64_t{0};
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> values_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
  void grow();
};

/// Block edge in voxels (a power of two).
inline constexpr int block_shift = 3;
inline constexpr int block_size = 1 << block_shift;

struct SparseVoxels {
  double voxel_size = 0.0;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< m, corner of voxel (0,0,0)
  std::vector<Eigen::Vector3i> coords;               ///< per occupied voxel, ≥ 0 on each axis
  std::vector<std::uint32_t> point_begin;            ///< CSR into point_index, size() + 1 entries
  std::vector<std::uint32_t> point_index;            ///< input point indices grouped by voxel
  std::vector<Eigen::Vector3i> block_coords;         ///< occupied blocks
  std::vector<std::uint32_t> block_begin;            ///< CSR into block_voxels
  std::vector<std::uint32_t> block_voxels;           ///< voxel indices grouped by block
  FlatIndex voxel_index;
  FlatIndex block_index;

  [[nodiscard]] std::size_t size() const { return coords.size(); }
  /// Voxel index at integer coordinates c, or -1 (c may be out of range).
  [[nodiscard]] std::int64_t find(const Eigen::Vector3i& c) const;
  /// Block index at block coordinates b, or -1.
  [[nodiscard]] std::int64_t find_block(const Eigen::Vector3i& b) const;
  /// Centre of voxel c in metres (c may be fractional).
  [[nodiscard]] Eigen::Vector3d centre(const Eigen::Vector3d& c) const {
    return origin + (c + Eigen::Vector3d::Constant(0.5)) * voxel_size;
  }
  /// Calls f(voxel index) for every occupied voxel whose coordinates lie in [lo, hi] (inclusive).
  template <class F>
  void for_each_in_box(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi, F&& f) const {
    const Eigen::Vector3i blo = lo.unaryExpr([](int v) { return v >> block_shift; });
    const Eigen::Vector3i bhi = hi.unaryExpr([](int v) { return v >> block_shift; });
    for (int bz = blo.z(); bz <= bhi.z(); ++bz)
      for (int by = blo.y(); by <= bhi.y(); ++by)
        for (int bx = blo.x(); bx <= bhi.x(); ++bx) {
          const std::int64_t b = find_block({bx, by, bz});
          if (b < 0) continue;
          for (std::uint32_t k = block_begin[b]; k < block_begin[b + 1]; ++k) {
            const std::uint32_t v = block_voxels[k];
            const Eigen::Vector3i& c = coords[v];
            if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) f(v);
          }
        }
  }
};

/// Indices of the 3x3x3 voxels around each occupied voxel (−1 where empty), x fastest; row v at
/// 27 v. Through a dense 8x8x8 table per block (2 KB each, blocks ≤ voxels), so each voxel's 27
/// neighbours cost array reads, not 27 hash probes (which took a fifth of Voxel-SIFT's time).
[[nodiscard]] std::vector<std::int32_t> neighbours27(const SparseVoxels& g);

/// Largest voxel count per axis (the packed key holds 21 bits per axis).
inline constexpr int max_axis_voxels = (1 << 21) - 64;

/// Voxelises the finite points of `cloud`. Throws fednav::Error when the cloud spans more than
/// max_axis_voxels voxels on an axis or has more than `max_voxels` occupied voxels.
[[nodiscard]] SparseVoxels build_sparse_voxels(const cloud::PointCloud& cloud, double voxel_size,
                                               std::size_t max_voxels);

}  // namespace fednav::features::detail
