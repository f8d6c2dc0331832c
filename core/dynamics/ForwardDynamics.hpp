// SPDX-License-Identifier: Apache-2.0
#pragma once
#include "dynamics/Actuation.hpp"
#include "dynamics/DynamicsWorkspace.hpp"

namespace wb::dynamics {

/// qdd = D^-1 (tau - c - g - friction): D by composite rigid bodies (+ rotor inertias with
/// motors), c + g by Newton-Euler, Cholesky solve. No allocation. Returns false if D is not
/// positive definite (qdd untouched).
bool forwardDynamics(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& tau,
                     const DynamicsOptions& opt, DynamicsWorkspace& ws, Eigen::Ref<Eigen::VectorXd> qdd) noexcept;

/// Inverse dynamics with the same options: tau = D qdd + c + g (+ rotor inertia, damping, friction).
void inverseDynamicsFull(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                         const DynamicsOptions& opt, DynamicsWorkspace& ws, Eigen::Ref<Eigen::VectorXd> tau) noexcept;

}  // namespace wb::dynamics
