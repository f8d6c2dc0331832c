// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <optional>
#include <string>

#include "kinematics/IkResult.hpp"
#include "math/Transform.hpp"
#include "model/RobotModel.hpp"

namespace wb::kinematics {

/// Closed-form inverse kinematics for 6R arms whose axes 2 and 3 are parallel and whose last
/// three axes meet in one point (RV-2F, Puma 560, IRp-6). Works on the product-of-exponentials
/// form at q = 0, taken from the model, so it needs no per-robot formulas: q1 from the
/// wrist centre's height along axis 2 (Paden-Kahan subproblem 4), q3 from the shoulder-wrist
/// distance (subproblem 3), q2 by subproblem 1, q4/q5 by subproblem 2 and q6 by subproblem 1.
/// Up to 8 solutions.
class SphericalWristIk {
 public:
  /// nullopt (and the reason in *whyNot) when the chain does not have this structure.
  static std::optional<SphericalWristIk> create(const model::RobotModel& m, std::string* whyNot = nullptr);

  /// All solutions for the tool pose `target` (world frame); `seed` orders them (nearest first)
  /// and picks among 2*pi-equivalent angles. flange = true: target is the last link frame.
  IkResult solve(const math::Transform& target, const Eigen::VectorXd& seed, bool flange = false) const;

 private:
  explicit SphericalWristIk(const model::RobotModel& m) : m_(&m) {}
  const model::RobotModel* m_;
  Eigen::Vector3d w_[6], r_[6];  // axes and axis points at q = 0
  Eigen::Vector3d wrist0_;       // wrist centre at q = 0
  math::Transform flange0_;      // last link frame at q = 0
  Eigen::Vector3d forward0_;     // horizontal reach direction at q = 0 (for the shoulder label)
};

}  // namespace wb::kinematics
