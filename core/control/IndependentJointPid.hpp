// SPDX-License-Identifier: Apache-2.0
#pragma once
// Independent-joint PD or PID: tau = kp e + kd e' + ki int(e), e = q_ref - q. No model; the
// integral term is what removes the steady-state error gravity leaves under plain PD.
#include "control/Gains.hpp"
#include "control/TorqueController.hpp"

namespace wb::control {

class IndependentJointPid final : public TorqueController {
 public:
  /// inertia: each joint's effective inertia for the Hurwitz check (e.g. diag of M at the start).
  IndependentJointPid(JointGains g, const Eigen::VectorXd& inertia);
  const char* name() const noexcept override { return g_.integral() ? "pid" : "pd"; }
  void reset() noexcept override { integral_.setZero(); }
  void step(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointReference& ref,
            Eigen::VectorXd& tau) noexcept override;

 private:
  JointGains g_;
  Eigen::VectorXd integral_;
};

}  // namespace wb::control
