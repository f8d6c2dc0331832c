// SPDX-License-Identifier: Apache-2.0
#pragma once
// The full-horizon MPC's plan for the GUI: the tool positions of its planned states, published
// by the engine's cycle into a latest-value buffer, drawn by the 3D view. Plain data, no waiting.
#include <array>

#include "concurrency/LatestValue.hpp"

namespace wb::nmpc {

struct PlannedPath {
  static constexpr int kMax = 64;
  int count = 0;                                     ///< points in use (the measured one first)
  std::array<std::array<double, 3>, kMax> points{};  ///< tool positions [m], base frame
};

using PlannedPathFeed = concurrency::LatestValue<PlannedPath>;

}  // namespace wb::nmpc
