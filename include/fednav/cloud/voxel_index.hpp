#pragma once
/// @file
/// Open-addressing hash from integer voxel coordinates (cloud::voxel_of) to a 32-bit slot: the one
/// lookup the voxel filters and the LiDAR odometry's local map do per point, kept flat (linear
/// probing, power-of-two capacity) because a node-based map costs a cache miss per lookup.

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fednav::cloud {

/// Slots of the occupied voxels, in the order the caller numbers them.
class VoxelIndex {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  /// Room for `count` keys without growing.
  void reserve(std::size_t count) {
    std::size_t capacity = 16;
    while (capacity < 2 * count) capacity *= 2;
    if (capacity > keys_.size()) rehash(capacity);
  }
  void clear() {
    keys_.clear();
    values_.clear();
    size_ = 0;
    mask_ = 0;
  }
  [[nodiscard]] std::size_t size() const { return size_; }

  /// The value stored for `key`, or kNone.
  [[nodiscard]] std::uint32_t find(const Eigen::Vector3i& key) const {
    if (size_ == 0) return kNone;
    for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
      if (values_[i] == kNone) return kNone;
      if (keys_[i] == key) return values_[i];
    }
  }

  /// Stores `value` for `key` unless the key is present; returns the stored value either way.
  std::uint32_t insert(const Eigen::Vector3i& key, std::uint32_t value) {
    if (2 * (size_ + 1) > keys_.size()) rehash(keys_.empty() ? 16 : 2 * keys_.size());
    for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
      if (values_[i] == kNone) {
        keys_[i] = key;
        values_[i] = value;
        ++size_;
        return value;
      }
      if (keys_[i] == key) return values_[i];
    }
  }

 private:
  [[nodiscard]] std::size_t slot(const Eigen::Vector3i& k) const {
    // Spatial hash of Teschner et al. 2003, spread by a Fibonacci multiplication.
    const std::uint64_t h = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.x())) * 73856093u) ^
                            (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.y())) * 19349669u) ^
                            (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.z())) * 83492791u);
    return static_cast<std::size_t>((h * 0x9E3779B97F4A7C15ull) >> 20) & mask_;
  }
  void rehash(std::size_t capacity) {
    std::vector<Eigen::Vector3i> old_keys(capacity);
    std::vector<std::uint32_t> old_values(capacity, kNone);
    old_keys.swap(keys_);
    old_values.swap(values_);
    mask_ = capacity - 1;
    size_ = 0;
    for (std::size_t i = 0; i < old_keys.size(); ++i) {
      if (old_values[i] != kNone) insert(old_keys[i], old_values[i]);
    }
  }

  std::vector<Eigen::Vector3i> keys_;
  std::vector<std::uint32_t> values_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace fednav::cloud
