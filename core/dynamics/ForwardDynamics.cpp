// SPDX-License-Identifier: Apache-2.0
#include "dynamics/ForwardDynamics.hpp"

#include "dynamics/MassMatrix.hpp"
#include "dynamics/NewtonEuler.hpp"

namespace wb::dynamics {

bool forwardDynamics(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& tau,
                     const DynamicsOptions& opt, DynamicsWorkspace& ws, Eigen::Ref<Eigen::VectorXd> qdd) noexcept {
  ws.tmp.setZero();
  inverseDynamics(m, q, qd, ws.tmp, m.gravity, ws, ws.rhs);  // c + g, and relR / relP for D
  massMatrixFromRelative(m, ws, ws.D);
  if (opt.motors) addReflectedInertia(m, ws.D);
  ws.rhs = tau - ws.rhs;
  if (opt.motors || opt.friction) {
    dissipativeTorque(m, qd, opt, ws.tmp);
    ws.rhs -= ws.tmp;
  }
  ws.llt.compute(ws.D);
  if (ws.llt.info() != Eigen::Success) return false;
  qdd = ws.rhs;
  ws.llt.solveInPlace(qdd);
  return true;
}

void inverseDynamicsFull(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                         const DynamicsOptions& opt, DynamicsWorkspace& ws, Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  inverseDynamics(m, q, qd, qdd, m.gravity, ws, tau);
  if (opt.motors)
    for (int i = 0; i < m.dof(); ++i)
      if (const auto& mo = m.joints[i].motor) tau[i] += mo->gearRatio * mo->gearRatio * mo->rotorInertia * qdd[i];
  if (opt.motors || opt.friction) {
    dissipativeTorque(m, qd, opt, ws.tmp);
    tau += ws.tmp;
  }
}

}  // namespace wb::dynamics
