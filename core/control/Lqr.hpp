// SPDX-License-Identifier: Apache-2.0
#pragma once
// LQR on the error system linearised about an operating point q0 (at rest, holding gravity):
// x = [q - q_ref; qd - qd_ref], A, B from central differences of the forward dynamics,
// K = R^-1 B^T P with P the Riccati solution; tau = ID(reference) - K x.
#include "control/TorqueController.hpp"
#include "dynamics/Actuation.hpp"
#include "dynamics/DynamicsWorkspace.hpp"
#include "model/RobotModel.hpp"

namespace wb::control {

/// A, B of x' = f(x, tau) at (q0, qd = 0, tau = g(q0)): x = [q; qd].
void linearizeDynamics(const model::RobotModel& m, const Eigen::VectorXd& q0, const dynamics::DynamicsOptions& opt,
                       Eigen::MatrixXd& A, Eigen::MatrixXd& B);

class Lqr final : public TorqueController {
 public:
  /// Q: 2n x 2n weight of [e; e'] (symmetric positive semi-definite), R: n x n torque weight
  /// (positive definite). Throws GainError when the weights are invalid or the Riccati
  /// solution does not stabilise the linearised system.
  Lqr(const model::RobotModel& m, const Eigen::VectorXd& q0, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
      dynamics::DynamicsOptions model = {});
  const char* name() const noexcept override { return "lqr"; }
  void step(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointReference& ref,
            Eigen::VectorXd& tau) noexcept override;
  const Eigen::MatrixXd& gain() const { return K_; }
  const Eigen::MatrixXd& riccati() const { return P_; }
  double riccatiResidual() const { return residual_; }
  /// Largest real part of the closed-loop eigenvalues of A - B K (negative: stable).
  double closedLoopAbscissa() const { return abscissa_; }

 private:
  const model::RobotModel& m_;
  dynamics::DynamicsOptions opt_;
  dynamics::DynamicsWorkspace ws_;
  Eigen::MatrixXd K_, P_;
  Eigen::VectorXd x_, ff_;
  double residual_ = 0, abscissa_ = 0;
};

}  // namespace wb::control
