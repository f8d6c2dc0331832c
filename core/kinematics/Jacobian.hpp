// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <Eigen/Core>

#include "kinematics/KinematicsWorkspace.hpp"

namespace wb::kinematics {

/// Geometric Jacobian in the base (world) frame, reference point = tool origin (or the flange),
/// rows vx vy vz wx wy wz. Reads a workspace filled by forwardKinematics; J must be 6 x dof.
void geometricJacobian(const model::RobotModel& m, const KinematicsWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> J,
                       bool flange = false) noexcept;

/// Analytic Jacobian: d/dq of (x, y, z, roll, pitch, yaw) with ZYX roll-pitch-yaw
/// (R = Rz(yaw) Ry(pitch) Rx(roll)). Undefined at pitch = +-pi/2: returns false there.
bool analyticJacobian(const model::RobotModel& m, const KinematicsWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> Ja,
                      bool flange = false) noexcept;

}  // namespace wb::kinematics
