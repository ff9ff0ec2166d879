#include <fednav/core/error.hpp>
#include <fednav/registration/correspondences.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace fednav::registration {
namespace {

features::Descriptors random_descriptors(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0F, 1.0F);
  features::Descriptors d(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) d(i, j) = u(rng);
  return d;
}

TEST(MatchDescriptors, RecoversAPermutationUnderNoise) {
  const int n = 300, dim = 33;
  const auto source = random_descriptors(n, dim, 1);
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(2));
  features::Descriptors target(n, dim);
  const auto noise = random_descriptors(n, dim, 3);
  for (int i = 0; i < n; ++i) target.row(perm[i]) = source.row(i) + 0.01F * noise.row(i);
  const auto matches = match_descriptors(source, target);
  ASSERT_EQ(matches.size(), static_cast<std::size_t>(n));
  for (const Correspondence& m : matches) EXPECT_EQ(static_cast<int>(m.target), perm[m.source]);
}

TEST(MatchDescriptors, RatioTestDropsAmbiguousMatches) {
  // Target rows 0 and 1 are near-copies of source row 0: the match is ambiguous.
  features::Descriptors source(2, 2), target(3, 2);
  source << 0.0F, 0.0F, 10.0F, 10.0F;
  target << 0.0F, 0.01F, 0.01F, 0.0F, 10.0F, 10.0F;
  MatchConfig config;
  config.mutual = false;
  const auto strict = match_descriptors(source, target, config);
  ASSERT_EQ(strict.size(), 1u);
  EXPECT_EQ(strict[0].source, 1u);
  EXPECT_EQ(strict[0].target, 2u);
  config.ratio = 1.0;
  EXPECT_EQ(match_descriptors(source, target, config).size(), 2u);
}

TEST(MatchDescriptors, MutualCheckDropsOneSidedMatches) {
  // Source rows 0 and 1 both have target row 0 as nearest; only row 0 is its nearest back.
  features::Descriptors source(2, 1), target(1, 1);
  source << 0.0F, 0.5F;
  target << 0.1F;
  MatchConfig config;
  config.ratio = 1.0;
  const auto mutual = match_descriptors(source, target, config);
  ASSERT_EQ(mutual.size(), 1u);
  EXPECT_EQ(mutual[0].source, 0u);
  config.mutual = false;
  EXPECT_EQ(match_descriptors(source, target, config).size(), 2u);
}

TEST(MatchDescriptors, MaxMatchesKeepsTheClosest) {
  features::Descriptors source(3, 1), target(3, 1);
  source << 0.0F, 10.0F, 20.0F;
  target << 0.3F, 10.1F, 20.2F;
  MatchConfig config;
  config.max_matches = 2;
  const auto matches = match_descriptors(source, target, config);
  ASSERT_EQ(matches.size(), 2u);
  EXPECT_EQ(matches[0].source, 1u);
  EXPECT_EQ(matches[1].source, 2u);
}

TEST(MatchDescriptors, BadInput) {
  EXPECT_TRUE(match_descriptors(features::Descriptors(0, 4), random_descriptors(5, 4, 1)).empty());
  EXPECT_THROW((void)match_descriptors(random_descriptors(5, 4, 1), random_descriptors(5, 3, 2)), Error);
  auto bad = random_descriptors(5, 4, 1);
  bad(2, 2) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW((void)match_descriptors(bad, random_descriptors(5, 4, 2)), Error);
  MatchConfig config;
  config.ratio = 0.0;
  EXPECT_THROW((void)match_descriptors(random_descriptors(5, 4, 1), random_descriptors(5, 4, 2), config), Error);
}

}  // namespace
}  // namespace fednav::registration
