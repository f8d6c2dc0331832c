// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <vector>

#include "math/Transform.hpp"
#include "model/RobotModel.hpp"

namespace wb::kinematics {

/// Preallocated results of forward kinematics for one model (all in the world frame).
struct KinematicsWorkspace {
  explicit KinematicsWorkspace(const model::RobotModel& m) : frames(m.dof() + 1), axisPoint(m.dof()), axisDir(m.dof()) {}
  std::vector<math::Transform> frames;     ///< [0] base frame 0, [i] frame of link i (when asked for)
  std::vector<Eigen::Vector3d> axisPoint;  ///< a point on joint i's axis
  std::vector<Eigen::Vector3d> axisDir;    ///< joint i's unit axis (motion direction if prismatic)
  math::Transform tool;                    ///< flange * model.tool

  const math::Transform& flange() const { return frames.back(); }
};

}  // namespace wb::kinematics
