// SPDX-License-Identifier: Apache-2.0
#pragma once
// Friction and DC-motor terms, joint side. A joint without motor data has none of them.
#include "dynamics/DynamicsWorkspace.hpp"

namespace wb::dynamics {

struct DynamicsOptions {
  bool motors = false;    ///< add reflected rotor inertia Rm^2 Am to D and motor damping Rm^2 Bm qd
  bool friction = false;  ///< add viscous Fv qd and Coulomb Fd sgn(qd)
  /// 0: exact sign (discontinuous at rest); > 0: Fd tanh(qd / smoothVelocity), for simulation.
  double smoothVelocity = 0.0;
};

/// Torque lost to friction (and motor damping, with motors) at velocity qd, to subtract from tau.
void dissipativeTorque(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& qd, const DynamicsOptions& opt,
                       Eigen::Ref<Eigen::VectorXd> out) noexcept;

/// Add Rm^2 Am on D's diagonal (the rotor inertias seen from the joints).
void addReflectedInertia(const model::RobotModel& m, Eigen::Ref<Eigen::MatrixXd> D) noexcept;

/// Joint torque of voltage-driven DC motors (armature inductance neglected):
/// tau = Rm Km (v - Kb Rm qd) / Ra. Joints without a full motor description get 0.
void motorTorqueFromVoltage(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& qd,
                            const Eigen::Ref<const Eigen::VectorXd>& volts, Eigen::Ref<Eigen::VectorXd> tau) noexcept;

}  // namespace wb::dynamics
