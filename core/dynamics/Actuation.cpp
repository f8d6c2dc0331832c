// SPDX-License-Identifier: Apache-2.0
#include "dynamics/Actuation.hpp"

#include <cmath>

namespace wb::dynamics {

void dissipativeTorque(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& qd, const DynamicsOptions& opt,
                       Eigen::Ref<Eigen::VectorXd> out) noexcept {
  for (int i = 0; i < m.dof(); ++i) {
    double t = 0;
    if (const auto& mo = m.joints[i].motor) {
      if (opt.friction) {
        const double sgn = opt.smoothVelocity > 0 ? std::tanh(qd[i] / opt.smoothVelocity)
                                                  : static_cast<double>((qd[i] > 0) - (qd[i] < 0));
        t += mo->viscousFriction * qd[i] + mo->coulombFriction * sgn;
      }
      if (opt.motors) t += mo->gearRatio * mo->gearRatio * mo->damping * qd[i];
    }
    out[i] = t;
  }
}

void addReflectedInertia(const model::RobotModel& m, Eigen::Ref<Eigen::MatrixXd> D) noexcept {
  for (int i = 0; i < m.dof(); ++i)
    if (const auto& mo = m.joints[i].motor) D(i, i) += mo->gearRatio * mo->gearRatio * mo->rotorInertia;
}

void motorTorqueFromVoltage(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& qd,
                            const Eigen::Ref<const Eigen::VectorXd>& volts, Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  for (int i = 0; i < m.dof(); ++i) {
    const auto& mo = m.joints[i].motor;
    if (!mo || mo->resistance <= 0) {
      tau[i] = 0;
      continue;
    }
    tau[i] = mo->gearRatio * mo->torqueConstant * (volts[i] - mo->backEmfConstant * mo->gearRatio * qd[i]) / mo->resistance;
  }
}

}  // namespace wb::dynamics
