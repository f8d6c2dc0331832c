// SPDX-License-Identifier: Apache-2.0
#include "nmpc/LevenbergMarquardt.hpp"

namespace wb::nmpc {

LevenbergMarquardt::LevenbergMarquardt(int n, int m, LmSettings s)
    : s_(s), r_(m), rTrial_(m), g_(n), delta_(n), trial_(n), diag_(n), J_(m, n), H_(n, n), ldlt_(n) {}

PowellResult LevenbergMarquardt::minimize(ResidualObjective& f, Eigen::VectorXd& x,
                                          const std::function<bool()>& expired) noexcept {
  PowellResult out;
  const Eigen::Index n = x.size();
  auto eval = [&](const Eigen::VectorXd& at, Eigen::VectorXd& r) {
    f.residuals(at, r);
    ++out.evaluations;
    return r.allFinite() ? r.squaredNorm() : std::numeric_limits<double>::infinity();
  };
  double cost = eval(x, r_);
  if (s_.probe > 0) {
    for (Eigen::Index i = 0; i < n; ++i)
      for (double sign : {1.0, -1.0}) {
        trial_ = x;
        trial_[i] += sign * s_.probe;
        const double c = eval(trial_, rTrial_);
        if (c < cost) {
          cost = c;
          x = trial_;
          r_.swap(rTrial_);
        }
      }
  }
  double lambda = s_.lambda;
  for (out.iterations = 0; out.iterations < s_.maxIterations; ++out.iterations) {
    if (expired && expired()) {
      out.stoppedByDeadline = true;
      break;
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      trial_ = x;
      trial_[j] += s_.difference;
      eval(trial_, rTrial_);
      J_.col(j) = (rTrial_ - r_) / s_.difference;
    }
    H_.noalias() = J_.transpose() * J_;
    g_.noalias() = J_.transpose() * r_;
    diag_ = H_.diagonal().cwiseMax(1e-9);
    bool accepted = false;
    for (int attempt = 0; attempt < 6 && !accepted; ++attempt) {
      H_.diagonal() += lambda * diag_;
      ldlt_.compute(H_);
      H_.diagonal() -= lambda * diag_;
      delta_ = -g_;
      ldlt_.solveInPlace(delta_);
      trial_ = x + delta_;
      const double c = eval(trial_, rTrial_);
      if (c < cost) {
        accepted = true;
        cost = c;
        x = trial_;
        r_.swap(rTrial_);
        lambda = std::max(lambda / 3, 1e-9);
      } else {
        lambda *= 8;
      }
    }
    if (!accepted || delta_.norm() < s_.stepTolerance) {
      ++out.iterations;
      break;
    }
  }
  out.value = cost;
  return out;
}

}  // namespace wb::nmpc
