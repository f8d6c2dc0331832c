// SPDX-License-Identifier: Apache-2.0
#include "control/SlotineLi.hpp"

#include "control/Gains.hpp"

namespace wb::control {

SlotineLi::SlotineLi(const model::RobotModel& m, SlotineLiGains g, Eigen::VectorXd phi0, bool actuation)
    : reg_(m, actuation), g_(std::move(g)), phi0_(std::move(phi0)) {
  const int n = m.dof(), p = reg_.parameters();
  if (g_.lambda.size() != n || g_.kd.size() != n)
    throw GainError("adaptive: lambda and kd need " + std::to_string(n) + " values");
  if (g_.gamma.size() != p || phi0_.size() != p)
    throw GainError("adaptive: gamma and the initial estimate need " + std::to_string(p) + " values");
  for (int i = 0; i < n; ++i) {
    if (!(g_.lambda[i] > 0)) throw GainError("adaptive: joint " + std::to_string(i + 1) + ": lambda must be > 0");
    if (!(g_.kd[i] > 0)) throw GainError("adaptive: joint " + std::to_string(i + 1) + ": kd must be > 0");
  }
  if (!(g_.gamma.array() >= 0).all() || !g_.gamma.allFinite()) throw GainError("adaptive: gamma must be >= 0 and finite");
  phi_ = phi0_;
  e_ = ed_ = s_ = v_ = a_ = Eigen::VectorXd::Zero(n);
  Y_ = Eigen::MatrixXd::Zero(n, p);
  ys_ = Eigen::VectorXd::Zero(p);
}

void SlotineLi::step(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointReference& ref,
                     Eigen::VectorXd& tau) noexcept {
  e_ = q - *ref.q;
  ed_ = qd - *ref.qd;
  s_ = ed_ + g_.lambda.cwiseProduct(e_);
  v_ = *ref.qd - g_.lambda.cwiseProduct(e_);
  a_ = *ref.qdd - g_.lambda.cwiseProduct(ed_);
  reg_.compute(q, qd, v_, a_, Y_);
  tau.noalias() = Y_ * phi_;
  tau -= g_.kd.cwiseProduct(s_);
  ys_.noalias() = Y_.transpose() * s_;
  phi_ -= dt * g_.gamma.cwiseProduct(ys_);
}

}  // namespace wb::control
