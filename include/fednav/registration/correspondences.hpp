#pragma once
/// @file
/// Keypoint correspondences from descriptors: nearest neighbours in descriptor space found with a
/// k-d tree (any dimension), filtered by Lowe's ratio test and by mutual consistency.

#include <fednav/features/keypoints.hpp>

#include <cstddef>
#include <vector>

namespace fednav::registration {

/// A source keypoint paired with a target keypoint.
struct Correspondence {
  std::size_t source = 0;  ///< index of the source keypoint
  std::size_t target = 0;  ///< index of the target keypoint
  double distance = 0.0;   ///< Euclidean descriptor distance (matching) or point distance (ICP)
};

/// How matches are kept.
struct MatchConfig {
  /// Lowe's ratio test: keep a match when d1 < ratio · d2 (d1, d2 the nearest and second nearest
  /// target descriptor distances). Range (0, 1]; lower → stricter; 1 → no ratio test.
  double ratio = 0.9;
  /// Keep a match only when the source descriptor is also the nearest to its target descriptor.
  bool mutual = true;
  /// Keep at most this many matches, those with the smallest descriptor distance first. 0 → all.
  std::size_t max_matches = 0;
};

/// Matches every source descriptor to its nearest target descriptor, then applies the ratio test
/// and the mutual check (row i of a matrix describes keypoint i). Result sorted by source index.
/// Throws fednav::Error when the column counts differ, a value is not finite, or the configuration
/// is out of range. Either side without rows → no matches.
[[nodiscard]] std::vector<Correspondence> match_descriptors(const features::Descriptors& source,
                                                            const features::Descriptors& target,
                                                            const MatchConfig& config = {});

}  // namespace fednav::registration
