// SPDX-License-Identifier: Apache-2.0
#pragma once
// Adaptive control with the filtered error (Slotine-Li): no measured acceleration needed.
//   e = q - q_ref, s = e' + Lambda e, v = qd_ref - Lambda e, a = qdd_ref - Lambda e'
//   tau = Y(q, qd, v, a) phi_hat - KD s,   phi_hat' = -Gamma Y^T s
// V = s^T M s / 2 + (phi_hat - phi)^T Gamma^-1 (phi_hat - phi) / 2 does not increase, so s -> 0
// and the tracking error with it, whatever the initial parameter estimate.
#include "control/Regressor.hpp"
#include "control/TorqueController.hpp"

namespace wb::control {

struct SlotineLiGains {
  Eigen::VectorXd lambda;  ///< 1/s, > 0 per joint
  Eigen::VectorXd kd;      ///< N m s/rad, > 0 per joint
  Eigen::VectorXd gamma;   ///< adaptation gain per parameter, >= 0 (0 freezes it)
};

class SlotineLi final : public TorqueController {
 public:
  /// phi0: the initial estimate (Regressor::parametersOf of a nominal model, or zeros).
  /// Throws GainError on bad sizes or signs.
  SlotineLi(const model::RobotModel& m, SlotineLiGains g, Eigen::VectorXd phi0, bool actuation = false);
  const char* name() const noexcept override { return "adaptive-slotine-li"; }
  void reset() noexcept override { phi_ = phi0_; }
  void step(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointReference& ref,
            Eigen::VectorXd& tau) noexcept override;
  const Eigen::VectorXd& estimate() const { return phi_; }

 private:
  Regressor reg_;
  SlotineLiGains g_;
  Eigen::VectorXd phi0_, phi_, e_, ed_, s_, v_, a_, ys_;
  Eigen::MatrixXd Y_;
};

}  // namespace wb::control
