// SPDX-License-Identifier: Apache-2.0
#pragma once
// Validating a model on data: the simulation fit 100 (1 - |y - y_hat| / |y - mean(y)|) (the
// simulation started from the data's first outputs, not from rest), the
// one-step-ahead fit, the residuals' autocorrelation and their cross-correlation with the
// input, each normalised, with the 99 % confidence bound 2.576 / sqrt(N) of white residuals
// independent of the input.
#include <Eigen/Core>
#include <vector>

#include "ident/PolyModel.hpp"

namespace wb::ident {

double fitPercent(const Eigen::VectorXd& y, const Eigen::VectorXd& yHat);

struct Correlations {
  std::vector<double> auto_;  ///< r_ee(tau) / r_ee(0), tau = 0..maxLag
  std::vector<double> cross;  ///< r_ue(tau), tau = -maxLag..maxLag (index tau + maxLag)
  double bound = 0;           ///< 99 %
  int maxLag = 0;
  /// Share of lags (tau != 0 for the autocorrelation) outside the bound.
  double autoOutside() const;
  double crossOutside() const;
};
Correlations residualCorrelations(const Eigen::VectorXd& u, const Eigen::VectorXd& e, int maxLag = 25);

struct Validation {
  double fitPercent = 0, oneStepFitPercent = 0;
  Correlations correlations;
};
Validation validate(const PolyModel& m, const Eigen::VectorXd& u, const Eigen::VectorXd& y, int maxLag = 25);

}  // namespace wb::ident
