// SPDX-License-Identifier: Apache-2.0
#pragma once
// Analytic first derivatives of the rigid-body dynamics, for optimal control (DDP):
//   d tau / d q, d tau / d qd of inverse dynamics (Newton-Euler), by propagating the 2n
//   tangents of every recursion quantity through the same local-frame recursion (forward-mode
//   differentiation by hand: exact, no step size), as Carpentier & Mansard (2018) do on
//   spatial algebra;
//   d qdd / d q, d qdd / d qd, d qdd / d tau of forward dynamics from them:
//   qdd = D^-1 (tau - h(q, qd)) gives d qdd / d x = -D^-1 d tau_ID / d x at qdd, and D^-1.
// Preallocated for one model; no allocation after construction.
#include <Eigen/Core>
#include <vector>

#include "dynamics/Actuation.hpp"
#include "dynamics/DynamicsWorkspace.hpp"

namespace wb::dynamics {

struct DerivativesWorkspace {
  explicit DerivativesWorkspace(const model::RobotModel& m);
  DynamicsWorkspace dyn;
  int n;
  // Tangents, 3 x 2n: columns 0..n-1 along q_j, n..2n-1 along qd_j.
  Eigen::Matrix<double, 3, Eigen::Dynamic> Tw, Tdw, Ta, Tap, Twl, Twxz, Tac, Ttmp, Tf, Tnm, Tfc;
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> TF, TM;  ///< per link: inertial force, moment
  Eigen::MatrixXd dtau;  ///< n x 2n
  Eigen::VectorXd qdd, dissipative;
};

/// d tau / d q and d tau / d qd of inverseDynamics (rigid links, gravity `gravity`, no external
/// wrench) at (q, qd, qdd). tau itself is written when `tau` is not null.
void inverseDynamicsDerivatives(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                                const Eigen::Vector3d& gravity, DerivativesWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> dtauDq,
                                Eigen::Ref<Eigen::MatrixXd> dtauDqd, Eigen::VectorXd* tau = nullptr) noexcept;

/// qdd = forwardDynamics(q, qd, tau) with the same options, and its derivatives (n x n each).
/// With friction, the Coulomb term is differentiated in its smooth form (tanh); with the exact
/// sign its derivative is 0 away from rest. Returns false if D is not positive definite.
bool forwardDynamicsDerivatives(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& tau,
                                const DynamicsOptions& opt, DerivativesWorkspace& ws, Eigen::Ref<Eigen::VectorXd> qdd,
                                Eigen::Ref<Eigen::MatrixXd> dqddDq, Eigen::Ref<Eigen::MatrixXd> dqddDqd,
                                Eigen::Ref<Eigen::MatrixXd> dqddDtau) noexcept;

}  // namespace wb::dynamics
