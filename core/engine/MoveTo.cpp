// SPDX-License-Identifier: Apache-2.0
#include "engine/MoveTo.hpp"

#include <cmath>
#include <stdexcept>

#include "trajectory/JointMove.hpp"

namespace wb::engine {

MoveTo::MoveTo(const model::RobotModel& m, const Eigen::VectorXd& target, double speedScale)
    : m_(m), target_(target), from_(target), scale_(speedScale) {
  if (target.size() != m.dof())
    throw std::invalid_argument("move: " + std::to_string(target.size()) + " joint values, the robot has " +
                                std::to_string(m.dof()));
  const int bad = m.firstJointOutsideLimits(target);
  if (bad >= 0)
    throw std::invalid_argument("move: the target of joint " + m.joints[static_cast<std::size_t>(bad)].name +
                                " is outside its limits");
  if (!(speedScale > 0 && speedScale <= 1)) throw std::invalid_argument("move: speed scale must be in (0, 1]");
}

void MoveTo::start(const MotionInput& in) noexcept {
  from_ = *in.lastCommand;
  t0_ = in.t;
  T_ = trajectory::moveDuration(m_, from_, target_, scale_, 0.1);  // the ptp5 timing; no allocation
}

MotionStatus MoveTo::step(const MotionInput& in, Eigen::VectorXd& qRef, Eigen::VectorXd& qCmd) noexcept {
  const double tau = std::min(1.0, std::max(0.0, (in.t - t0_) / T_));
  const double s = tau * tau * tau * (10 + tau * (-15 + 6 * tau));
  qRef = from_ + s * (target_ - from_);
  qCmd = qRef;
  return tau >= 1.0 ? MotionStatus::Finished : MotionStatus::Running;
}

}  // namespace wb::engine
