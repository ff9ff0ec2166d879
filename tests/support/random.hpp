#pragma once
// Random vectors for tests, their coordinates drawn in a fixed order. In
// Eigen::Vector3d(N(rng), N(rng), N(rng)) the order of the draws is the compiler's choice (GCC
// evaluates the arguments right to left, clang left to right), so one seed would give other data,
// and other figures, with another compiler. These draw the last coordinate first: GCC's order, the
// one the tests' thresholds were set with.

#include <Eigen/Core>

namespace fednav::test {

template <class Distribution, class Engine>
Eigen::Vector2d draw2(Distribution& d, Engine& rng) {
  const double y = d(rng);
  const double x = d(rng);
  return {x, y};
}

template <class Distribution, class Engine>
Eigen::Vector3d draw3(Distribution& d, Engine& rng) {
  const double z = d(rng);
  const double y = d(rng);
  const double x = d(rng);
  return {x, y, z};
}

}  // namespace fednav::test
