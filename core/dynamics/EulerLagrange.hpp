// SPDX-License-Identifier: Apache-2.0
#pragma once
// The Euler-Lagrange formulation, built independently of Newton-Euler: link centre-of-mass
// Jacobians give D(q) and g(q); analytic derivatives of those Jacobians give dD/dq, hence
// the Christoffel symbols, C(q, qd) and Ddot. No allocation.
#include "dynamics/DynamicsWorkspace.hpp"

namespace wb::dynamics {

/// Centre-of-mass Jacobians of every link into ws.Jv / ws.Jw (and FK into ws.kin).
void linkJacobians(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q, DynamicsWorkspace& ws) noexcept;

/// D = sum_l m_l Jv_l^T Jv_l + Jw_l^T R_l I_l R_l^T Jw_l. Calls linkJacobians.
void massMatrixLagrange(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q, DynamicsWorkspace& ws,
                        Eigen::Ref<Eigen::MatrixXd> D) noexcept;

/// g = -sum_l m_l Jv_l^T gravity (the gradient of the potential energy).
void gravityLagrange(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q, DynamicsWorkspace& ws,
                     Eigen::Ref<Eigen::VectorXd> g) noexcept;

/// dD/dq_k for every k into ws.dD[k] (after linkJacobians at the same q).
void massMatrixDerivatives(const model::RobotModel& m, DynamicsWorkspace& ws) noexcept;

/// C(q, qd) from the Christoffel symbols c_ijk = (dD_kj/dq_i + dD_ki/dq_j - dD_ij/dq_k) / 2,
/// C_kj = sum_i c_ijk qd_i, so that Ddot - 2C is skew-symmetric. Computes what it needs.
void coriolisMatrix(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& qd, DynamicsWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> C) noexcept;

/// Ddot = sum_k dD/dq_k qd_k (after massMatrixDerivatives).
void massMatrixRate(const DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& qd,
                    Eigen::Ref<Eigen::MatrixXd> Ddot) noexcept;

/// tau = D qdd + C qd + g, all from the Lagrangian side.
void inverseDynamicsLagrange(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                             const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                             DynamicsWorkspace& ws, Eigen::Ref<Eigen::VectorXd> tau) noexcept;

}  // namespace wb::dynamics
