// SPDX-License-Identifier: Apache-2.0
#pragma once
// Controllers that use the robot model (the constant model plus a preallocated workspace):
//  - PD+ (gravity compensation): tau = kp e + kd e' + g(q); Lyapunov-stable for a set point.
//  - Feedforward: tau = ID(q_ref, qd_ref, qdd_ref) + kp e + kd e' (the inverse plant of the
//    reference, with a light PD for what the model does not know).
//  - Computed torque: tau = M(q) (qdd_ref + kd e' + kp e [+ ki int e]) + c(q, qd) + g(q): the
//    error obeys e'' + kd e' + kp e (+ ki int e) = 0, gains per unit inertia.
#include "control/Gains.hpp"
#include "control/TorqueController.hpp"
#include "dynamics/Actuation.hpp"
#include "dynamics/DynamicsWorkspace.hpp"
#include "model/RobotModel.hpp"

namespace wb::control {

class PdGravity final : public TorqueController {
 public:
  PdGravity(const model::RobotModel& m, JointGains g);
  const char* name() const noexcept override { return "pd+gravity"; }
  void step(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointReference& ref,
            Eigen::VectorXd& tau) noexcept override;

 private:
  const model::RobotModel& m_;
  JointGains g_;
  dynamics::DynamicsWorkspace ws_;
  Eigen::VectorXd grav_;
};

class Feedforward final : public TorqueController {
 public:
  Feedforward(const model::RobotModel& m, JointGains g, dynamics::DynamicsOptions model = {});
  const char* name() const noexcept override { return "feedforward"; }
  void step(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointReference& ref,
            Eigen::VectorXd& tau) noexcept override;

 private:
  const model::RobotModel& m_;
  JointGains g_;
  dynamics::DynamicsOptions opt_;
  dynamics::DynamicsWorkspace ws_;
  Eigen::VectorXd ff_;
};

class ComputedTorque final : public TorqueController {
 public:
  /// Gains per unit inertia (kp in 1/s^2, kd in 1/s, ki in 1/s^3; ki empty: PD).
  ComputedTorque(const model::RobotModel& m, JointGains g, dynamics::DynamicsOptions model = {});
  const char* name() const noexcept override { return g_.integral() ? "computed-torque-pid" : "computed-torque-pd"; }
  void reset() noexcept override { integral_.setZero(); }
  void step(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointReference& ref,
            Eigen::VectorXd& tau) noexcept override;

 private:
  const model::RobotModel& m_;
  JointGains g_;
  dynamics::DynamicsOptions opt_;
  dynamics::DynamicsWorkspace ws_;
  Eigen::VectorXd integral_, a_;
};

}  // namespace wb::control
