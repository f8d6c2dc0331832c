// SPDX-License-Identifier: Apache-2.0
#pragma once
// Obstacles on line: the cameras' fusion publishes spheres into a latest-value buffer, the
// NMPC in the engine takes the freshest set at the start of a step. Plain data, no waiting,
// no allocation on either side; a slow camera never stalls the cycle.
#include <array>

#include "concurrency/LatestValue.hpp"

namespace wb::world {

struct ObstacleSet {
  static constexpr int kMax = 8;
  int count = 0;
  double stamp = 0;                                   ///< s, when the cameras saw them
  std::array<std::array<double, 4>, kMax> spheres{};  ///< x, y, z, radius [m], base frame
};

using ObstacleFeed = concurrency::LatestValue<ObstacleSet>;

}  // namespace wb::world
