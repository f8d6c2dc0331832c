// SPDX-License-Identifier: Apache-2.0
#include "nmpc/Powell.hpp"

namespace wb::nmpc {

Powell::Powell(int n, PowellSettings s) : s_(s), dir_(Eigen::MatrixXd::Identity(n, n)), start_(n), trial_(n), step_(n) {}

PowellResult Powell::minimize(Objective& f, Eigen::VectorXd& x, const std::function<bool()>& expired) noexcept {
  PowellResult r;
  const Eigen::Index n = x.size();
  dir_.setIdentity();  // every call starts from the coordinate directions, as the thesis does
  for (r.iterations = 0; r.iterations < s_.maxIterations; ++r.iterations) {
    start_ = x;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (expired && expired()) {
        r.stoppedByDeadline = true;
        r.value = f(x);
        ++r.evaluations;
        return r;
      }
      const auto d = dir_.col(i);
      const double alpha = goldenSection(
          s_.lineLo, s_.lineHi, s_.lineTolerance,
          [&](double a) {
            trial_ = x + a * d;
            return f(trial_);
          },
          &r.evaluations);
      x += alpha * d;
    }
    step_ = x - start_;
    const double delta = step_.norm();
    if (delta < s_.stepTolerance) {
      ++r.iterations;
      break;
    }
    dir_.col(r.iterations % n) = step_ / delta;
  }
  r.value = f(x);
  ++r.evaluations;
  return r;
}

}  // namespace wb::nmpc
