// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <Eigen/Core>

#include "kinematics/KinematicsWorkspace.hpp"

namespace wb::kinematics {

/// Joint axes and the tool for configuration q (size dof), and with
/// linkFrames the link frames of the robot file too (ws.frames). No allocation.
void forwardKinematics(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q, KinematicsWorkspace& ws,
                       bool linkFrames = true) noexcept;

/// Convenience: the tool (or, with flange = true, the last link frame) pose. Allocates a workspace.
math::Transform toolPose(const model::RobotModel& m, const Eigen::VectorXd& q, bool flange = false);

}  // namespace wb::kinematics
