// SPDX-License-Identifier: Apache-2.0
#include "engine/FollowTrajectory.hpp"

#include <stdexcept>

namespace wb::engine {

FollowTrajectory::FollowTrajectory(std::shared_ptr<const trajectory::JointTrajectory> traj, double startTolerance)
    : traj_(std::move(traj)), tolerance_(startTolerance) {
  if (!traj_) throw std::invalid_argument("FollowTrajectory: no trajectory");
  qd_.resize(traj_->dof());
  qdd_.resize(traj_->dof());
}

void FollowTrajectory::start(const MotionInput& in) noexcept {
  t0_ = in.t;
  Eigen::VectorXd& q0 = qd_;  // scratch, overwritten in step()
  traj_->evaluate(traj_->startTime(), q0, qdd_, qdd_);
  badStart_ = q0.size() != in.lastCommand->size() || ((q0 - *in.lastCommand).cwiseAbs().maxCoeff() > tolerance_);
}

MotionStatus FollowTrajectory::step(const MotionInput& in, Eigen::VectorXd& qRef, Eigen::VectorXd& qCmd) noexcept {
  if (badStart_) {
    qRef = *in.lastCommand;
    qCmd = *in.lastCommand;
    return MotionStatus::Fault;
  }
  const double t = traj_->startTime() + (in.t - t0_);
  traj_->evaluate(t, qRef, qd_, qdd_);
  qCmd = qRef;
  return t >= traj_->endTime() ? MotionStatus::Finished : MotionStatus::Running;
}

}  // namespace wb::engine
