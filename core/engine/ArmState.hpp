// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <array>
#include <cstdint>

namespace wb::engine {

/// The arm's joint state as the engine publishes it (plain data, fixed size).
struct ArmState {
  static constexpr int kMaxJoints = 8;
  std::uint64_t sequence = 0;  ///< increases with every publish
  double time = 0;             ///< s
  int dof = 0;
  std::array<double, kMaxJoints> q{};   ///< rad or m
  std::array<double, kMaxJoints> qd{};  ///< rad/s or m/s
};

}  // namespace wb::engine
