// SPDX-License-Identifier: Apache-2.0
#include "engine/TrajectoryRun.hpp"

#include <stdexcept>
#include <string>

#include "engine/FollowTrajectory.hpp"
#include "engine/MoveTo.hpp"
#include "engine/Sequence.hpp"

namespace wb::engine {

std::shared_ptr<MotionGenerator> trajectoryRun(const model::RobotModel& m,
                                               std::shared_ptr<const trajectory::JointTrajectory> traj, double leadSpeed) {
  if (!traj) throw std::invalid_argument("no trajectory to run");
  if (traj->dof() != m.dof())
    throw std::invalid_argument("the trajectory has " + std::to_string(traj->dof()) + " joints, the " + m.name + " " +
                                std::to_string(m.dof()));
  Eigen::VectorXd first(traj->dof()), qd(traj->dof()), qdd(traj->dof());
  traj->evaluate(traj->startTime(), first, qd, qdd);
  auto lead = std::make_shared<MoveTo>(m, first, leadSpeed);
  return std::make_shared<Sequence>(std::move(lead), std::make_shared<FollowTrajectory>(std::move(traj)));
}

}  // namespace wb::engine
