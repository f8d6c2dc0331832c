// SPDX-License-Identifier: Apache-2.0
#pragma once
// The penalty of the thesis's appendix D, with its constants, in joint space:
//   f(p) = sum_i 10 ((start_i - p_i) 0.03)^4          velocity: stay near where the arm is
//        + sum_i 8 (end_i - p_i)^2                     end point: reach the reference
//        + sum_obstacles 0.005 prod_j [atan(10 (p_j - (c_j - r_j))) - atan(10 (p_j - (c_j + r_j)))]
// Obstacles are axis-aligned boxes in joint space (centre c, half-size r per joint).
#include <Eigen/Core>
#include <vector>

namespace wb::nmpc {

struct JointBox {
  Eigen::VectorXd centre, halfSize;  ///< rad
  bool contains(const Eigen::VectorXd& p) const;
  /// Largest |p_j - c_j| - r_j over joints: > 0 outside (how far, in the worst joint), <= 0 inside.
  double distance(const Eigen::VectorXd& p) const;
};

struct PenaltyWeights {
  double velocity = 10, velocityScale = 0.03;
  double endPoint = 8;
  double obstacle = 0.005, obstacleEdge = 10;
};

double penalty(const Eigen::VectorXd& p, const Eigen::VectorXd& start, const Eigen::VectorXd& end,
               const std::vector<JointBox>& obstacles, const PenaltyWeights& w = {}) noexcept;

}  // namespace wb::nmpc
