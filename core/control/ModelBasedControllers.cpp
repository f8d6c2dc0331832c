// SPDX-License-Identifier: Apache-2.0
#include "control/ModelBasedControllers.hpp"

#include "dynamics/ForwardDynamics.hpp"
#include "dynamics/NewtonEuler.hpp"

namespace wb::control {

namespace {
Eigen::VectorXd ones(int n) { return Eigen::VectorXd::Ones(n); }
JointGains withZeroKi(JointGains g) {
  if (g.ki.size() == 0) g.ki = Eigen::VectorXd::Zero(g.kp.size());
  return g;
}
}  // namespace

PdGravity::PdGravity(const model::RobotModel& m, JointGains g) : m_(m), g_(withZeroKi(std::move(g))), ws_(m) {
  checkGains(g_, m.dof(), ones(m.dof()), "PD+gravity");
  if (g_.integral()) throw GainError("PD+gravity: takes no ki (use PID or computed torque with PID)");
  grav_ = Eigen::VectorXd::Zero(m.dof());
}

void PdGravity::step(double, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointReference& ref,
                     Eigen::VectorXd& tau) noexcept {
  dynamics::gravityTorque(m_, q, ws_, grav_);
  tau = g_.kp.cwiseProduct(*ref.q - q) + g_.kd.cwiseProduct(*ref.qd - qd) + grav_;
}

Feedforward::Feedforward(const model::RobotModel& m, JointGains g, dynamics::DynamicsOptions model)
    : m_(m), g_(withZeroKi(std::move(g))), opt_(model), ws_(m) {
  checkGains(g_, m.dof(), ones(m.dof()), "feedforward");
  ff_ = Eigen::VectorXd::Zero(m.dof());
}

void Feedforward::step(double, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointReference& ref,
                       Eigen::VectorXd& tau) noexcept {
  dynamics::inverseDynamicsFull(m_, *ref.q, *ref.qd, *ref.qdd, opt_, ws_, ff_);
  tau = ff_ + g_.kp.cwiseProduct(*ref.q - q) + g_.kd.cwiseProduct(*ref.qd - qd);
}

ComputedTorque::ComputedTorque(const model::RobotModel& m, JointGains g, dynamics::DynamicsOptions model)
    : m_(m), g_(withZeroKi(std::move(g))), opt_(model), ws_(m) {
  checkGains(g_, m.dof(), ones(m.dof()), g_.integral() ? "computed torque (PID)" : "computed torque (PD)");
  integral_ = Eigen::VectorXd::Zero(m.dof());
  a_ = Eigen::VectorXd::Zero(m.dof());
}

void ComputedTorque::step(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointReference& ref,
                          Eigen::VectorXd& tau) noexcept {
  for (int i = 0; i < q.size(); ++i) {
    const double e = (*ref.q)[i] - q[i];
    integral_[i] += e * dt;
    a_[i] = (*ref.qdd)[i] + g_.kd[i] * ((*ref.qd)[i] - qd[i]) + g_.kp[i] * e + g_.ki[i] * integral_[i];
  }
  // tau = M(q) a + c(q, qd) + g(q) (+ the modelled motor and friction terms): inverse dynamics at the measured state.
  dynamics::inverseDynamicsFull(m_, q, qd, a_, opt_, ws_, tau);
}

}  // namespace wb::control
