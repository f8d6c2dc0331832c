// SPDX-License-Identifier: Apache-2.0
#include "control/IndependentJointPid.hpp"

namespace wb::control {

IndependentJointPid::IndependentJointPid(JointGains g, const Eigen::VectorXd& inertia) : g_(std::move(g)) {
  const int n = static_cast<int>(g_.kp.size());
  checkGains(g_, n, inertia, g_.integral() ? "PID" : "PD");
  if (g_.ki.size() == 0) g_.ki = Eigen::VectorXd::Zero(n);
  integral_ = Eigen::VectorXd::Zero(n);
}

void IndependentJointPid::step(double dt, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointReference& ref,
                               Eigen::VectorXd& tau) noexcept {
  for (int i = 0; i < q.size(); ++i) {
    const double e = (*ref.q)[i] - q[i];
    integral_[i] += e * dt;
    tau[i] = g_.kp[i] * e + g_.kd[i] * ((*ref.qd)[i] - qd[i]) + g_.ki[i] * integral_[i];
  }
}

}  // namespace wb::control
