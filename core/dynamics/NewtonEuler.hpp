// SPDX-License-Identifier: Apache-2.0
#pragma once
// Recursive Newton-Euler inverse dynamics and what derives from it.
#include "dynamics/DynamicsWorkspace.hpp"

namespace wb::dynamics {

/// tau = D(q) qdd + C(q, qd) qd + g(q) - J^T w_ext for rigid links (no motors, no friction),
/// with `gravity` in the base frame. No allocation.
void inverseDynamics(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                     const Eigen::Vector3d& gravity, DynamicsWorkspace& ws, Eigen::Ref<Eigen::VectorXd> tau,
                     const Wrench* external = nullptr) noexcept;

/// The same with the model's gravity.
inline void inverseDynamics(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                            DynamicsWorkspace& ws, Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  inverseDynamics(m, q, qd, qdd, m.gravity, ws, tau);
}

/// g(q): the torques that hold the arm still against gravity.
void gravityTorque(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q, DynamicsWorkspace& ws,
                   Eigen::Ref<Eigen::VectorXd> g) noexcept;

/// c = C(q, qd) qd (Coriolis and centrifugal torques, no gravity).
void coriolisVector(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& qd, DynamicsWorkspace& ws, Eigen::Ref<Eigen::VectorXd> c) noexcept;

}  // namespace wb::dynamics
