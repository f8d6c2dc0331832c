// SPDX-License-Identifier: Apache-2.0
#pragma once
// Polynomials in the backward shift q^-1 as coefficient vectors p[0] + p[1] q^-1 + ...,
// the discrete filter y = (b / a) x with zero initial conditions, products, and the roots
// with the stabilisation used by the identification: a root outside the unit circle is
// reflected to 1 / conj(root), which keeps the spectrum and makes the polynomial stable.
#include <Eigen/Core>
#include <complex>
#include <vector>

namespace wb::ident {

/// y = (b / a) x, a[0] != 0 (normalised by it), zero initial conditions.
Eigen::VectorXd filter(const Eigen::VectorXd& b, const Eigen::VectorXd& a, const Eigen::VectorXd& x);
Eigen::VectorXd polyMul(const Eigen::VectorXd& p, const Eigen::VectorXd& q);
/// Roots in z of z^n p(z^-1) = p[0] z^n + ... + p[n] (the poles or zeros of p(q^-1)).
std::vector<std::complex<double>> roots(const Eigen::VectorXd& p);
/// True when every root lies strictly inside the unit circle (by `margin`).
bool isStable(const Eigen::VectorXd& p, double margin = 0.0);
/// p with every root outside the circle of radius 1 - margin reflected inside (monic kept).
Eigen::VectorXd stabilise(const Eigen::VectorXd& p, double margin = 1e-3);

}  // namespace wb::ident
