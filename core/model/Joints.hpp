// SPDX-License-Identifier: Apache-2.0
#pragma once
// The fixed-size joint vector of everything that crosses a thread or a wire (the engine's
// published state, its samples, a link's exchange): plain data, no allocation. Robots with
// more joints than this are refused by the engine and the links.
#include <array>

namespace wb::model {

inline constexpr int kMaxJoints = 8;
using Joints = std::array<double, kMaxJoints>;  ///< rad or m (or their rates), by joint

}  // namespace wb::model
