// SPDX-License-Identifier: Apache-2.0
#pragma once
// URDF import and export. Import (urdfdom) turns the file's serial chain into a RobotModel:
// each moving joint's origin and axis, limits, <dynamics> friction, inertials, the tool frame
// (the leaf after the last moving joint) and visuals (meshes resolved: package://, file://,
// relative to the file). Fixed links are lumped into the moving link they hang from. What a
// serial-chain model cannot represent is refused with the element named: floating and planar
// joints, mimic joints, branches with moving joints on more than one side, moving links
// without <inertial>, zero-length axes. Export writes any model as URDF so that the same arm
// opens in other robotics tools: import(export(m)) has m's kinematics and dynamics.
#include <string>

#include "model/RobotModel.hpp"

namespace wb::model {

/// Throws ModelError naming the file and the element.
RobotModel importUrdfString(const std::string& xml, const std::string& origin);
RobotModel importUrdfFile(const std::string& path);

/// The model as URDF text. `notes` receives what URDF cannot hold (acceleration limits,
/// motor data other than friction, a gravity other than -z).
std::string exportUrdf(const RobotModel& m, std::vector<std::string>* notes = nullptr);

}  // namespace wb::model
