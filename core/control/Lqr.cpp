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
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd qp = q0, qm = q0;
    qp[j] += h;
    qm[j] -= h;
    dynamics::forwardDynamics(m, qp, zero, tau0, opt, ws, qdd);
    dynamics::forwardDynamics(m, qm, zero, tau0, opt, ws, qddm);
    A.block(n, j, n, 1) = (qdd - qddm) / (2 * h);
    Eigen::VectorXd vp = zero, vm = zero;
    vp[j] = h;
    vm[j] = -h;
    dynamics::forwardDynamics(m, q0, vp, tau0, opt, ws, qdd);
    dynamics::forwardDynamics(m, q0, vm, tau0, opt, ws, qddm);
    A.block(n, n + j, n, 1) = (qdd - qddm) / (2 * h);
    Eigen::VectorXd tp = tau0, tm = tau0;
    tp[j] += h;
    tm[j] -= h;
    dynamics::forwardDynamics(m, q0, zero, tp, opt, ws, qdd);
    dynamics::forwardDynamics(m, q0, zero, tm, opt, ws, qddm);
    B.block(n, j, n, 1) = (qdd - qddm) / (2 * h);
  }
}

Lqr::Lqr(const model::RobotModel& m, const Eigen::VectorXd& q0, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
         dynamics::DynamicsOptions model)
    : m_(m), opt_(model), ws_(m) {
  const int n = m.dof();
  if (q0.size() != n) throw GainError("LQR: the operating point needs " + std::to_string(n) + " joint values");
  if (Q.rows() != 2 * n || Q.cols() != 2 * n) throw GainError("LQR: Q must be " + std::to_string(2 * n) + " x " + std::to_string(2 * n));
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
    s << "LQR: the Riccati solution does not stabilise the linearised arm (residual " << residual_
      << ", closed-loop abscissa " << abscissa_ << "); check that Q weighs every joint";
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
