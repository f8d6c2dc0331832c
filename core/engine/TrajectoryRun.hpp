// SPDX-License-Identifier: Apache-2.0
#pragma once
// *Run trajectory* as one motion: from wherever the arm is, a joint move to the trajectory's
// first point, then the trajectory itself, so a trajectory never starts with a jump.
#include <memory>

#include "engine/MotionGenerator.hpp"
#include "model/RobotModel.hpp"
#include "trajectory/JointTrajectory.hpp"

namespace wb::engine {

/// The lead-in runs at `leadSpeed` (a share of the joint limits, as MoveTo). Throws
/// std::invalid_argument when `traj` is missing or has another joint count than `m`.
[[nodiscard]] std::shared_ptr<MotionGenerator> trajectoryRun(const model::RobotModel& m,
                                                             std::shared_ptr<const trajectory::JointTrajectory> traj,
                                                             double leadSpeed = 0.3);

}  // namespace wb::engine
