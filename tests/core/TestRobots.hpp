// SPDX-License-Identifier: Apache-2.0
#pragma once
// Helpers shared by the core tests: shipped robots and seeded random configurations.
#include <random>
#include <string>
#include <vector>

#include "model/RobotLoader.hpp"

namespace wb::test {

inline const std::vector<std::string>& shippedRobots() {
  static const std::vector<std::string> names{"rv2f", "stanford", "irp6", "puma560", "twolink"};
  return names;
}

/// Uniform random configuration inside the joint limits (shrunk by `margin` of each range).
inline Eigen::VectorXd randomConfiguration(const model::RobotModel& m, std::mt19937& rng, double margin = 0.02) {
  Eigen::VectorXd q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    const auto& l = m.joints[i].limits;
    const double span = l.max - l.min;
    std::uniform_real_distribution<double> u(l.min + margin * span, l.max - margin * span);
    q[i] = u(rng);
  }
  return q;
}

}  // namespace wb::test
