// SPDX-License-Identifier: Apache-2.0
#pragma once
// The workbench's faster NMPC solver: Gauss-Newton on the residuals with Levenberg-Marquardt
// damping and a forward-difference Jacobian, warm-started from the previous step's decision.
// Before the first Gauss-Newton step it probes +-probe along each coordinate once (2n
// evaluations, as one sweep of Powell's line searches): the obstacle terms are flat across
// a path that runs through a box's centre, where a gradient alone cannot choose a side.
// Anytime: a deadline checked before each Jacobian keeps the best point so far.
// Preallocated; minimize() does not allocate.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <functional>
#include <limits>

#include "nmpc/NmpcCost.hpp"
#include "nmpc/Powell.hpp"

namespace wb::nmpc {

struct LmSettings {
  int maxIterations = 8;
  double probe = 0.05;          ///< rad; 0 turns the probe off
  double difference = 1e-6;     ///< forward-difference step [rad]
  double lambda = 1e-3;         ///< initial damping (relative to diag(J^T J))
  double stepTolerance = 1e-5;  ///< stop when the step is below this [rad]
};

class LevenbergMarquardt {
 public:
  LevenbergMarquardt(int n, int residuals, LmSettings s = {});
  const LmSettings& settings() const { return s_; }
  /// Minimise |r(x)|^2 from x (overwritten with the result).
  PowellResult minimize(ResidualObjective& f, Eigen::VectorXd& x, const std::function<bool()>& expired = {}) noexcept;

 private:
  LmSettings s_;
  Eigen::VectorXd r_, rTrial_, g_, delta_, trial_, diag_;
  Eigen::MatrixXd J_, H_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

}  // namespace wb::nmpc
