#include "features/sparse_voxels.hpp"

#include <fednav/core/error.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace fednav::features::detail {
namespace {

std::uint64_t pack(const Eigen::Vector3i& c) {
  return static_cast<std::uint64_t>(c.x()) | static_cast<std::uint64_t>(c.y()) << 21 |
         static_cast<std::uint64_t>(c.z()) << 42;
}

bool in_range(const Eigen::Vector3i& c) { return (c.array() >= 0).all() && (c.array() < (1 << 21)).all(); }

std::size_t slot(std::uint64_t key, std::size_t mask) {
  key ^= key >> 31;
  key *= 0x9E3779B97F4A7C15ull;
  return static_cast<std::size_t>(key >> 17) & mask;
}

}  // namespace

void FlatIndex::reserve(std::size_t n) {
  std::size_t cap = 16;
  while (cap < 2 * n) cap <<= 1;
  keys_.assign(cap, empty);
  values_.assign(cap, 0);
  mask_ = cap - 1;
  size_ = 0;
}

void FlatIndex::grow() {
  std::vector<std::uint64_t> keys = std::move(keys_);
  std::vector<std::uint32_t> values = std::move(values_);
  reserve(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i] != empty) find_or_insert(keys[i], values[i]);
  }
}

std::uint32_t FlatIndex::find_or_insert(std::uint64_t key, std::uint32_t value) {
  if (keys_.empty() || 2 * (size_ + 1) > keys_.size()) grow();
  for (std::size_t s = slot(key, mask_);; s = (s + 1) & mask_) {
    if (keys_[s] == key) return values_[s];
    if (keys_[s] == empty) {
      keys_[s] = key;
      values_[s] = value;
      ++size_;
      return value;
    }
  }
}

std::int64_t FlatIndex::find(std::uint64_t key) const {
  if (keys_.empty()) return -1;
  for (std::size_t s = slot(key, mask_);; s = (s + 1) & mask_) {
    if (keys_[s] == key) return values_[s];
    if (keys_[s] == empty) return -1;
  }
}

std::int64_t SparseVoxels::find(const Eigen::Vector3i& c) const { return in_range(c) ? voxel_index.find(pack(c)) : -1; }

std::int64_t SparseVoxels::find_block(const Eigen::Vector3i& b) const {
  return in_range(b) ? block_index.find(pack(b)) : -1;
}

namespace {

constexpr std::uint32_t kNoGroup = std::numeric_limits<std::uint32_t>::max();

/// The grid's origin: the finite points' lower corner less one block, so that neighbour
/// coordinates stay ≥ 0. False when there is no finite point.
bool place_origin(const cloud::PointCloud& cloud, SparseVoxels& g) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& p : cloud.points) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!(lo.x() <= hi.x())) return false;
  const Eigen::Vector3d extent = (hi - lo) / g.voxel_size;
  if (extent.maxCoeff() >= static_cast<double>(max_axis_voxels)) {
    throw Error("voxel grid: the cloud spans " + std::to_string((hi - lo).maxCoeff()) + " m, more than " +
                std::to_string(max_axis_voxels) + " voxels of " + std::to_string(g.voxel_size) +
                " m on one axis (crop it or use a larger voxel)");
  }
  g.origin = lo - Eigen::Vector3d::Constant(block_size * g.voxel_size);
  return true;
}

/// CSR grouping: begin[k]..begin[k + 1] index the members of group k in input order, from each
/// member's group (kNoGroup: none) and the group sizes.
void group_members(const std::vector<std::uint32_t>& group_of, const std::vector<std::uint32_t>& counts,
                   std::vector<std::uint32_t>& begin, std::vector<std::uint32_t>& members) {
  begin.assign(counts.size() + 1, 0);
  for (std::size_t k = 0; k < counts.size(); ++k) begin[k + 1] = begin[k] + counts[k];
  members.resize(begin.back());
  std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
  for (std::size_t i = 0; i < group_of.size(); ++i) {
    if (group_of[i] != kNoGroup) members[fill[group_of[i]]++] = static_cast<std::uint32_t>(i);
  }
}

/// The occupied voxels of the finite points (coords, in scan order) and the points in each.
void occupy_voxels(const cloud::PointCloud& cloud, std::size_t max_voxels, SparseVoxels& g) {
  const double inv = 1.0 / g.voxel_size;
  std::vector<std::uint32_t> voxel_of_point(cloud.size(), kNoGroup);
  std::vector<std::uint32_t> counts;
  g.voxel_index.reserve(cloud.size() / 4 + 16);
  // Consecutive points of a scan mostly share a voxel: the last key found skips most hash probes.
  std::uint64_t last_key = ~std::uint64_t{0};
  std::uint32_t last_voxel = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    if (!p.allFinite()) continue;
    const Eigen::Vector3i c = ((p - g.origin) * inv).array().floor().cast<int>();
    const std::uint64_t key = pack(c);
    if (key == last_key) {
      ++counts[last_voxel];
      voxel_of_point[i] = last_voxel;
      continue;
    }
    const auto id = static_cast<std::uint32_t>(g.coords.size());
    const std::uint32_t v = g.voxel_index.find_or_insert(key, id);
    last_key = key;
    last_voxel = v;
    if (v == id) {
      if (g.coords.size() >= max_voxels) {
        throw Error("voxel grid: more than " + std::to_string(max_voxels) + " occupied voxels of " +
                    std::to_string(g.voxel_size) + " m (raise the limit or use a larger voxel)");
      }
      g.coords.push_back(c);
      counts.push_back(0);
    }
    ++counts[v];
    voxel_of_point[i] = v;
  }
  group_members(voxel_of_point, counts, g.point_begin, g.point_index);
}

/// The occupied blocks of the voxels and the voxels in each.
void occupy_blocks(SparseVoxels& g) {
  std::vector<std::uint32_t> block_of_voxel(g.coords.size());
  std::vector<std::uint32_t> block_counts;
  g.block_index.reserve(g.coords.size() / 8 + 16);
  // Voxels are numbered in scan order, so consecutive ones mostly share a block, as above.
  std::uint64_t last_block_key = ~std::uint64_t{0};
  std::uint32_t last_block = 0;
  for (std::size_t v = 0; v < g.coords.size(); ++v) {
    const Eigen::Vector3i b = g.coords[v].unaryExpr([](int x) { return x >> block_shift; });
    const std::uint64_t key = pack(b);
    if (key == last_block_key) {
      ++block_counts[last_block];
      block_of_voxel[v] = last_block;
      continue;
    }
    const auto id = static_cast<std::uint32_t>(g.block_coords.size());
    const std::uint32_t k = g.block_index.find_or_insert(key, id);
    last_block_key = key;
    last_block = k;
    if (k == id) {
      g.block_coords.push_back(b);
      block_counts.push_back(0);
    }
    ++block_counts[k];
    block_of_voxel[v] = k;
  }
  group_members(block_of_voxel, block_counts, g.block_begin, g.block_voxels);
}

}  // namespace

SparseVoxels build_sparse_voxels(const cloud::PointCloud& cloud, double voxel_size, std::size_t max_voxels) {
  SparseVoxels g;
  g.voxel_size = voxel_size;
  if (!place_origin(cloud, g)) return g;  // no finite point
  occupy_voxels(cloud, max_voxels, g);
  occupy_blocks(g);
  return g;
}

std::vector<std::int32_t> neighbours27(const SparseVoxels& g) {
  constexpr int cells = block_size * block_size * block_size;
  constexpr int mask = block_size - 1;
  const auto cell = [](int x, int y, int z) {
    return static_cast<std::size_t>(((z & mask) * block_size + (y & mask)) * block_size + (x & mask));
  };
  std::vector<std::int32_t> local(g.block_coords.size() * cells, -1);
  for (std::size_t b = 0; b < g.block_coords.size(); ++b) {
    for (std::uint32_t k = g.block_begin[b]; k < g.block_begin[b + 1]; ++k) {
      const std::uint32_t v = g.block_voxels[k];
      const Eigen::Vector3i& c = g.coords[v];
      local[b * cells + cell(c.x(), c.y(), c.z())] = static_cast<std::int32_t>(v);
    }
  }
  std::vector<std::int32_t> nbr(g.size() * 27);
  std::int64_t around[27];  // the blocks around b, x fastest (−1: empty)
  for (std::size_t b = 0; b < g.block_coords.size(); ++b) {
    int q = 0;
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) around[q++] = g.find_block(g.block_coords[b] + Eigen::Vector3i(x, y, z));
    for (std::uint32_t k = g.block_begin[b]; k < g.block_begin[b + 1]; ++k) {
      const std::uint32_t v = g.block_voxels[k];
      const Eigen::Vector3i l = g.coords[v].unaryExpr([](int x) { return x & mask; });
      std::int32_t* row = &nbr[27 * static_cast<std::size_t>(v)];
      int n = 0;
      for (int z = l.z() - 1; z <= l.z() + 1; ++z)
        for (int y = l.y() - 1; y <= l.y() + 1; ++y)
          for (int x = l.x() - 1; x <= l.x() + 1; ++x) {
            // The neighbouring block on each axis: −1, 0 or +1 (one voxel's step leaves the block
            // at most once).
            const std::int64_t nb =
                around[((z >> block_shift) + 1) * 9 + ((y >> block_shift) + 1) * 3 + (x >> block_shift) + 1];
            row[n++] = nb < 0 ? -1 : local[static_cast<std::size_t>(nb) * cells + cell(x, y, z)];
          }
    }
  }
  return nbr;
}

}  // namespace fednav::features::detail
