// SPDX-License-Identifier: Apache-2.0
#include "control/Riccati.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>
#include <stdexcept>

namespace wb::control {

double careResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                    const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd G = B * R.llt().solve(B.transpose());
  return (A.transpose() * P + P * A - P * G * P + Q).cwiseAbs().maxCoeff();
}

CareResult solveCare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n || R.rows() != B.cols() || R.cols() != B.cols())
    throw std::invalid_argument("Riccati: A n x n, B n x m, Q n x n, R m x m expected");
  Eigen::LLT<Eigen::MatrixXd> rl(R);
  if (rl.info() != Eigen::Success) throw std::invalid_argument("Riccati: R must be symmetric positive definite");
  const Eigen::MatrixXd G = B * rl.solve(B.transpose());
  Eigen::MatrixXd Z(2 * n, 2 * n);
  Z << A, -G, -Q, -A.transpose();
  CareResult r;
  const double size = static_cast<double>(2 * n);
  for (r.iterations = 1; r.iterations <= 100; ++r.iterations) {
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(Z);
    const double det = std::abs(lu.determinant());
    // Scaling by |det Z|^(1/2n) makes the iteration converge in a few steps.
    const double c = (det > 0 && std::isfinite(det)) ? std::pow(det, 1.0 / size) : 1.0;
    const Eigen::MatrixXd next = 0.5 * (Z / c + c * lu.inverse());
    const double change = (next - Z).norm();
    Z = next;
    if (change <= 1e-13 * Z.norm()) {
      r.converged = true;
      break;
    }
  }
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << Z.topRightCorner(n, n), Z.bottomRightCorner(n, n) + I;
  rhs << Z.topLeftCorner(n, n) + I, Z.bottomLeftCorner(n, n);
  r.P = -lhs.colPivHouseholderQr().solve(rhs);
  r.P = 0.5 * (r.P + r.P.transpose());
  r.residual = careResidual(A, B, Q, R, r.P);
  return r;
}

}  // namespace wb::control
