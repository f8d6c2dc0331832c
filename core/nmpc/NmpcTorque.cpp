// SPDX-License-Identifier: Apache-2.0
#include "nmpc/NmpcTorque.hpp"

namespace wb::nmpc {

NmpcTorque::NmpcTorque(std::shared_ptr<const model::RobotModel> m, std::shared_ptr<const trajectory::JointTrajectory> ref,
                       std::vector<JointBox> boxes, std::vector<Sphere> spheres, NmpcOptions opt)
    : nmpc_(std::move(m), std::move(ref), std::move(boxes), std::move(spheres), withPdPlus(opt)) {
  p_ = Eigen::VectorXd::Zero(nmpc_.reference().dof());
  reset();
}

const char* NmpcTorque::name() const noexcept { return controllerName(nmpc_.options().solver); }

void NmpcTorque::reset() noexcept {
  t_ = nmpc_.reference().startTime();
  nmpc_.reset();
}

void NmpcTorque::step(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const control::JointReference&,
                      Eigen::VectorXd& tau) noexcept {
  nmpc_.solve(t_, q, qd, p_);
  if (nmpc_.mpc()) tau = p_;  // the MPC's decision is the torque itself
  else nmpc_.cost().predictor().input(q, qd, p_, tau);
  t_ += dt;
}

}  // namespace wb::nmpc
