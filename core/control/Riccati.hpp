// SPDX-License-Identifier: Apache-2.0
#pragma once
// The continuous algebraic Riccati equation A^T P + P A - P B R^-1 B^T P + Q = 0, solved by
// the matrix sign function of the Hamiltonian (Newton iteration with determinant scaling),
// then P from the stable invariant subspace by least squares.
#include <Eigen/Core>

namespace wb::control {

struct CareResult {
  Eigen::MatrixXd P;
  bool converged = false;
  int iterations = 0;
  double residual = 0;  ///< max |A^T P + P A - P B R^-1 B^T P + Q|
};

/// Throws std::invalid_argument on mismatched sizes or an R that is not positive definite.
CareResult solveCare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);
double careResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                    const Eigen::MatrixXd& P);

}  // namespace wb::control
