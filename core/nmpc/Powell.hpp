// SPDX-License-Identifier: Apache-2.0
#pragma once
// Powell's conjugate-direction method with golden-section line searches, as the thesis's
// appendix D runs it: at most `maxIterations` outer iterations over n directions, each line
// search on [lineLo, lineHi] to width `lineTolerance`, stop when the outer step is below
// `stepTolerance`, direction (iteration mod n) replaced by the normalised total step.
// Anytime: a deadline checked between line searches stops it with the best point so far.
// Preallocated; minimize() does not allocate.
#include <Eigen/Core>
#include <functional>

namespace wb::nmpc {

/// f(x); called many times per minimisation, must not allocate.
class Objective {
 public:
  virtual ~Objective() = default;
  virtual double operator()(const Eigen::VectorXd& x) noexcept = 0;
};

struct PowellSettings {
  int maxIterations = 6;
  double lineLo = -0.05, lineHi = 0.05;
  double lineTolerance = 0.01;
  double stepTolerance = 0.01;
};

struct PowellResult {
  double value = 0;
  int iterations = 0;
  int evaluations = 0;
  bool stoppedByDeadline = false;
};

/// Golden-section minimum of g on [a, b] to width tol (the thesis's GoldenRatioMethod).
template <class G>
double goldenSection(double a, double b, double tol, G&& g, int* evaluations = nullptr) {
  constexpr double k = 0.6180339887498949;  // (sqrt(5) - 1) / 2
  double xL = b - k * (b - a), xR = a + k * (b - a);
  double fL = g(xL), fR = g(xR);
  int evals = 2;
  while (b - a > tol) {
    if (fL < fR) {
      b = xR;
      xR = xL;
      fR = fL;
      xL = b - k * (b - a);
      fL = g(xL);
    } else {
      a = xL;
      xL = xR;
      fL = fR;
      xR = a + k * (b - a);
      fR = g(xR);
    }
    ++evals;
  }
  if (evaluations) *evaluations += evals;
  return 0.5 * (a + b);
}

class Powell {
 public:
  Powell(int n, PowellSettings s = {});
  const PowellSettings& settings() const { return s_; }
  /// Minimise f from x (overwritten with the result). `expired` (may be empty) is asked before
  /// every line search; when it says true the best point so far is kept.
  PowellResult minimize(Objective& f, Eigen::VectorXd& x, const std::function<bool()>& expired = {}) noexcept;

 private:
  PowellSettings s_;
  Eigen::MatrixXd dir_;
  Eigen::VectorXd start_, trial_, step_;
};

}  // namespace wb::nmpc
