// SPDX-License-Identifier: Apache-2.0
#pragma once
#include "kinematics/IkResult.hpp"
#include "math/Transform.hpp"
#include "model/RobotModel.hpp"

namespace wb::kinematics {

/// Closed form when the chain allows it (all solutions), damped least squares otherwise.
/// When no exact solution lies within the limits, the closest configuration found by damped
/// least squares is returned with its residual and reachable = false.
IkResult solveIk(const model::RobotModel& m, const math::Transform& target, const Eigen::VectorXd& seed, bool flange = false);

}  // namespace wb::kinematics
