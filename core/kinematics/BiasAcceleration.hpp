// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <Eigen/Core>

#include "kinematics/KinematicsWorkspace.hpp"

namespace wb::kinematics {

/// Jdot(q, qd) qd of the tool: its linear and angular acceleration at zero joint acceleration,
/// (ax, ay, az, alpha_x, alpha_y, alpha_z) in the base frame. Reads a workspace filled by
/// forwardKinematics at q. No allocation.
Eigen::Matrix<double, 6, 1> toolBiasAcceleration(const model::RobotModel& m, const KinematicsWorkspace& ws,
                                                 const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept;

}  // namespace wb::kinematics
