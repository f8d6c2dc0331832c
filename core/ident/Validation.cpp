// SPDX-License-Identifier: Apache-2.0
#include "ident/Validation.hpp"

#include <cmath>

namespace wb::ident {

double fitPercent(const Eigen::VectorXd& y, const Eigen::VectorXd& yHat) {
  const double spread = (y.array() - y.mean()).matrix().norm();
  if (spread == 0) return 0;
  return 100.0 * (1.0 - (y - yHat).norm() / spread);
}

double Correlations::autoOutside() const {
  int n = 0;
  for (std::size_t k = 1; k < auto_.size(); ++k) n += std::abs(auto_[k]) > bound;
  return auto_.size() > 1 ? static_cast<double>(n) / static_cast<double>(auto_.size() - 1) : 0;
}

double Correlations::crossOutside() const {
  int n = 0;
  for (double c : cross) n += std::abs(c) > bound;
  return cross.empty() ? 0 : static_cast<double>(n) / static_cast<double>(cross.size());
}

Correlations residualCorrelations(const Eigen::VectorXd& u, const Eigen::VectorXd& e, int maxLag) {
  Correlations c;
  c.maxLag = maxLag;
  const Eigen::Index N = e.size();
  c.bound = 2.576 / std::sqrt(static_cast<double>(N));
  const Eigen::VectorXd ec = (e.array() - e.mean()).matrix(), uc = (u.array() - u.mean()).matrix();
  const double ree0 = ec.squaredNorm() / static_cast<double>(N), ruu0 = uc.squaredNorm() / static_cast<double>(N);
  for (int tau = 0; tau <= maxLag; ++tau) {
    double s = 0;
    for (Eigen::Index t = tau; t < N; ++t) s += ec[t] * ec[t - tau];
    c.auto_.push_back(ree0 > 0 ? s / static_cast<double>(N) / ree0 : 0);
  }
  const double norm = std::sqrt(ree0 * ruu0);
  for (int tau = -maxLag; tau <= maxLag; ++tau) {
    double s = 0;
    for (Eigen::Index t = std::max<Eigen::Index>(0, tau); t < N && t - tau < N; ++t) s += ec[t] * uc[t - tau];
    c.cross.push_back(norm > 0 ? s / static_cast<double>(N) / norm : 0);
  }
  return c;
}

Validation validate(const PolyModel& m, const Eigen::VectorXd& u, const Eigen::VectorXd& y, int maxLag) {
  Validation v;
  v.fitPercent = fitPercent(y, m.simulate(u, y));
  v.oneStepFitPercent = fitPercent(y, m.predict(u, y));
  v.correlations = residualCorrelations(u, m.residuals(u, y), maxLag);
  return v;
}

}  // namespace wb::ident
