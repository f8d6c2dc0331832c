// SPDX-License-Identifier: Apache-2.0
#include "ident/Polynomial.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace wb::ident {

Eigen::VectorXd filter(const Eigen::VectorXd& b, const Eigen::VectorXd& a, const Eigen::VectorXd& x) {
  const Eigen::Index n = x.size(), nb = b.size(), na = a.size();
  Eigen::VectorXd y(n);
  const double a0 = a[0];
  for (Eigen::Index t = 0; t < n; ++t) {
    double s = 0;
    for (Eigen::Index k = 0; k < nb && k <= t; ++k) s += b[k] * x[t - k];
    for (Eigen::Index k = 1; k < na && k <= t; ++k) s -= a[k] * y[t - k];
    y[t] = s / a0;
  }
  return y;
}

Eigen::VectorXd polyMul(const Eigen::VectorXd& p, const Eigen::VectorXd& q) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(p.size() + q.size() - 1);
  for (Eigen::Index i = 0; i < p.size(); ++i)
    for (Eigen::Index j = 0; j < q.size(); ++j) r[i + j] += p[i] * q[j];
  return r;
}

std::vector<std::complex<double>> roots(const Eigen::VectorXd& p) {
  // Trailing zero coefficients are roots at z = 0 of the q^-1 form: drop them as such.
  Eigen::Index n = p.size() - 1;
  std::vector<std::complex<double>> r;
  while (n > 0 && p[n] == 0) {
    r.emplace_back(0.0, 0.0);
    --n;
  }
  if (n <= 0) return r;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index k = 0; k < n; ++k) companion(0, k) = -p[k + 1] / p[0];
  for (Eigen::Index k = 1; k < n; ++k) companion(k, k - 1) = 1;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(companion, false);
  for (Eigen::Index k = 0; k < n; ++k) r.push_back(es.eigenvalues()[k]);
  return r;
}

bool isStable(const Eigen::VectorXd& p, double margin) {
  for (const auto& z : roots(p))
    if (std::abs(z) >= 1.0 - margin) return false;
  return true;
}

Eigen::VectorXd stabilise(const Eigen::VectorXd& p, double margin) {
  if (p.size() <= 1) return p;
  std::vector<std::complex<double>> r = roots(p);
  bool changed = false;
  for (auto& z : r)
    if (const double m = std::abs(z); m >= 1.0 - margin) {
      z = std::polar(std::min(m > 1.0 ? 1.0 / m : m, 1.0 - margin), std::arg(z));  // 1 / conj(z), kept off the circle
      changed = true;
    }
  if (!changed) return p;
  // Rebuild p[0] * prod (1 - z_k q^-1).
  std::vector<std::complex<double>> c{1.0};
  for (const auto& z : r) {
    std::vector<std::complex<double>> next(c.size() + 1, 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      next[i] += c[i];
      next[i + 1] -= z * c[i];
    }
    c = next;
  }
  Eigen::VectorXd out(p.size());
  for (Eigen::Index i = 0; i < p.size(); ++i) out[i] = p[0] * c[static_cast<std::size_t>(i)].real();
  return out;
}

}  // namespace wb::ident
