// SPDX-License-Identifier: Apache-2.0
#include "control/Lqr.hpp"

#include <Eigen/Eigenvalues>
#include <sstream>

#include "control/Gains.hpp"
#include "control/Riccati.hpp"
#include "dynamics/ForwardDynamics.hpp"
#include "dynamics/NewtonEuler.hpp"

namespace wb::control {

void linearizeDynamics(const model::RobotModel& m, const Eigen::VectorXd& q0, const dynamics::DynamicsOptions& opt,
                       Eigen::MatrixXd& A, Eigen::MatrixXd& B) {
  const int n = m.dof();
  dynamics::DynamicsWorkspace ws(m);
  Eigen::VectorXd tau0(n), qdd(n), qddm(n);
  dynamics::gravityTorque(m, q0, ws, tau0);
  A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  B = Eigen::MatrixXd::Zero(2 * n, n);
  A.topRightCorner(n, n).setIdentity();
  const double h = 1e-6;
  // Central difference of qdd = FD(q, qd, tau) in the j-th entry of one of the three arguments.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  auto column = [&](int which, int j) {
    Eigen::VectorXd args[2][3] = {{q0, zero, tau0}, {q0, zero, tau0}};
    args[0][which][j] += h;
    args[1][which][j] -= h;
    dynamics::forwardDynamics(m, args[0][0], args[0][1], args[0][2], opt, ws, qdd);
    dynamics::forwardDynamics(m, args[1][0], args[1][1], args[1][2], opt, ws, qddm);
    return Eigen::VectorXd((qdd - qddm) / (2 * h));
  };
  for (int j = 0; j < n; ++j) {
    A.block(n, j, n, 1) = column(0, j);
    A.block(n, n + j, n, 1) = column(1, j);
    B.block(n, j, n, 1) = column(2, j);
  }
}

Lqr::Lqr(const model::RobotModel& m, const Eigen::VectorXd& q0, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
         dynamics::DynamicsOptions model)
    : m_(m), opt_(model), ws_(m) {
  const int n = m.dof();
  if (q0.size() != n) throw GainError("LQR: the operating point needs " + std::to_string(n) + " joint values");
  if (Q.rows() != 2 * n || Q.cols() != 2 * n)
    throw GainError("LQR: Q must be " + std::to_string(2 * n) + " x " + std::to_string(2 * n));
  if (R.rows() != n || R.cols() != n) throw GainError("LQR: R must be " + std::to_string(n) + " x " + std::to_string(n));
  if ((Q - Q.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1 + Q.cwiseAbs().maxCoeff()))
    throw GainError("LQR: Q must be symmetric");
  if (Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Q).eigenvalues().minCoeff() < -1e-12)
    throw GainError("LQR: Q must be positive semi-definite");
  if (Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(R).eigenvalues().minCoeff() <= 0)
    throw GainError("LQR: R must be positive definite");
  Eigen::MatrixXd A, B;
  linearizeDynamics(m, q0, opt_, A, B);
  const CareResult care = solveCare(A, B, Q, R);
  P_ = care.P;
  residual_ = care.residual;
  K_ = R.llt().solve(B.transpose() * P_);
  abscissa_ = (A - B * K_).eigenvalues().real().maxCoeff();
  if (!care.converged || !(abscissa_ < 0)) {
    std::ostringstream s;
    s << "LQR: the Riccati solution does not stabilise the linearised arm (residual " << residual_ << ", closed-loop abscissa "
      << abscissa_ << "); check that Q weighs every joint";
    throw GainError(s.str());
  }
  x_ = Eigen::VectorXd::Zero(2 * n);
  ff_ = Eigen::VectorXd::Zero(n);
}

void Lqr::step(double, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const JointReference& ref,
               Eigen::VectorXd& tau) noexcept {
  const int n = static_cast<int>(q.size());
  x_.head(n) = q - *ref.q;
  x_.tail(n) = qd - *ref.qd;
  dynamics::inverseDynamicsFull(m_, *ref.q, *ref.qd, *ref.qdd, opt_, ws_, ff_);
  tau = ff_;
  tau.noalias() -= K_ * x_;
}

}  // namespace wb::control
