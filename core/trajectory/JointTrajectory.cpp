// SPDX-License-Identifier: Apache-2.0
#include "trajectory/JointTrajectory.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <stdexcept>

namespace wb::trajectory {

const char* methodName(Method m) {
  switch (m) {
    case Method::Ptp3: return "ptp3";
    case Method::Ptp5: return "ptp5";
    case Method::Spline3: return "spline3";
    case Method::Spline5: return "spline5";
    case Method::Bspline2: return "bspline2";
  }
  return "?";
}
const std::vector<Method>& allMethods() {
  static const std::vector<Method> all{Method::Ptp3, Method::Ptp5, Method::Spline3, Method::Spline5, Method::Bspline2};
  return all;
}
bool parseMethod(const std::string& s, Method& out) {
  for (Method m : allMethods())
    if (s == methodName(m)) {
      out = m;
      return true;
    }
  return false;
}

namespace {

int segmentOf(const std::vector<double>& t, double& time) {
  time = std::clamp(time, t.front(), t.back());
  const auto it = std::upper_bound(t.begin(), t.end(), time);
  return std::clamp(static_cast<int>(it - t.begin()) - 1, 0, static_cast<int>(t.size()) - 2);
}

// Per segment and joint, polynomial coefficients in local time tau = t - t_k (lowest first).
class PiecewisePolynomial : public JointTrajectory {
 public:
  PiecewisePolynomial(Method m, std::vector<double> t, int n, int degree)
      : JointTrajectory(m, t.front(), t.back(), n), t_(std::move(t)), deg_(degree),
        coef_(t_.size() - 1, Eigen::MatrixXd::Zero(n, degree + 1)) {}
  Eigen::MatrixXd& coefficients(int segment) { return coef_[segment]; }

  void evaluate(double time, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                Eigen::Ref<Eigen::VectorXd> qdd) const override {
    const int s = segmentOf(t_, time);
    const double tau = time - t_[s];
    const Eigen::MatrixXd& c = coef_[s];
    for (int j = 0; j < n_; ++j) {
      double p = 0, d = 0, dd = 0;
      for (int k = deg_; k >= 0; --k) {  // Horner for the value and both derivatives
        dd = dd * tau + 2 * d;
        d = d * tau + p;
        p = p * tau + c(j, k);
      }
      q[j] = p, qd[j] = d, qdd[j] = dd;
    }
  }

 private:
  std::vector<double> t_;
  int deg_;
  std::vector<Eigen::MatrixXd> coef_;
};

// Hermite boundary matrix: rows give q, q', q'' at tau = 0 and tau = T of sum c_k tau^k.
Eigen::MatrixXd hermiteMatrix(int degree, double T) {
  const int m = degree + 1, per = m / 2;  // conditions per end: 2 (cubic) or 3 (quintic)
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, m);
  for (int end = 0; end < 2; ++end) {
    const double tau = end ? T : 0.0;
    for (int d = 0; d < per; ++d)
      for (int k = d; k < m; ++k) {
        double f = 1;
        for (int r = 0; r < d; ++r) f *= (k - r);
        A(end * per + d, k) = f * std::pow(tau, k - d);
      }
  }
  return A;
}

// Every segment's coefficients from boundary values, as one block-diagonal system: block s is
// hermiteMatrix(degree, h_s). With equal segment times all blocks are the same matrix, factored once.
std::unique_ptr<PiecewisePolynomial> hermite(Method m, const Knots& k, int degree, const std::vector<Eigen::VectorXd>& v,
                                             const std::vector<Eigen::VectorXd>& a) {
  const int n = static_cast<int>(k.q.front().size()), S = static_cast<int>(k.t.size()) - 1;
  auto traj = std::make_unique<PiecewisePolynomial>(m, k.t, n, degree);
  const double h0 = k.t[1] - k.t[0];
  bool equal = true;
  for (int s = 0; s < S; ++s) equal &= std::abs((k.t[s + 1] - k.t[s]) - h0) < 1e-12 * std::max(1.0, h0);
  Eigen::PartialPivLU<Eigen::MatrixXd> shared;
  if (equal) shared.compute(hermiteMatrix(degree, h0));
  const int per = (degree + 1) / 2;
  for (int s = 0; s < S; ++s) {
    const double h = k.t[s + 1] - k.t[s];
    if (!(h > 0)) throw std::invalid_argument("knot times must increase");
    Eigen::PartialPivLU<Eigen::MatrixXd> own;
    if (!equal) own.compute(hermiteMatrix(degree, h));
    const auto& lu = equal ? shared : own;
    Eigen::MatrixXd rhs(degree + 1, n);
    for (int end = 0; end < 2; ++end) {
      const int knot = s + end;
      rhs.row(end * per) = k.q[knot].transpose();
      rhs.row(end * per + 1) = v[knot].transpose();
      if (per == 3) rhs.row(end * per + 2) = a[knot].transpose();
    }
    traj->coefficients(s) = lu.solve(rhs).transpose();
  }
  return traj;
}

// Clamped C2 cubic spline: knot velocities from the tridiagonal continuity system (Thomas).
std::vector<Eigen::VectorXd> clampedSplineVelocities(const Knots& k) {
  const int N = static_cast<int>(k.t.size()), n = static_cast<int>(k.q.front().size());
  std::vector<Eigen::VectorXd> v(N, Eigen::VectorXd::Zero(n));
  if (N < 3) return v;
  const int M = N - 2;  // unknowns v_1 .. v_{N-2}
  std::vector<double> lo(M), di(M), up(M);
  std::vector<Eigen::VectorXd> r(M);
  for (int i = 1; i <= M; ++i) {
    const double hp = k.t[i] - k.t[i - 1], hn = k.t[i + 1] - k.t[i];
    lo[i - 1] = hn;
    di[i - 1] = 2 * (hp + hn);
    up[i - 1] = hp;
    r[i - 1] = 3 * (hn * (k.q[i] - k.q[i - 1]) / hp + hp * (k.q[i + 1] - k.q[i]) / hn);
  }
  for (int i = 1; i < M; ++i) {  // forward elimination (diagonally dominant: no pivoting needed)
    const double w = lo[i] / di[i - 1];
    di[i] -= w * up[i - 1];
    r[i] -= w * r[i - 1];
  }
  v[M] = r[M - 1] / di[M - 1];
  for (int i = M - 2; i >= 0; --i) v[i + 1] = (r[i] - up[i] * v[i + 2]) / di[i];
  return v;
}

class QuadraticBezier : public JointTrajectory {
 public:
  explicit QuadraticBezier(const Knots& k)
      : JointTrajectory(Method::Bspline2, k.t.front(), k.t.back(), static_cast<int>(k.q.front().size())), t_(k.t) {
    const int S = static_cast<int>(k.t.size()) - 1;
    // In joint space the tangents at two knots rarely meet. Keep consecutive control points
    // collinear (exact G1) by carrying the direction in: segment s leaves its first knot along d
    // (the knot velocity for the first segment, the previous segment's incoming direction after
    // that) and its middle control point is the point of that line nearest the tangent line at
    // the next knot. Where the tangents do meet (planar data) this is their intersection.
    Eigen::VectorXd d = k.qd.front();
    for (int s = 0; s < S; ++s) {
      const Eigen::VectorXd &p0 = k.q[s], &p2 = k.q[s + 1], &v2 = k.qd[s + 1];
      const Eigen::VectorXd chord = p2 - p0;
      if (d.norm() < 1e-12 * std::max(1.0, chord.norm())) d = chord;
      Eigen::VectorXd p1 = 0.5 * (p0 + p2);
      double a = -1;
      Eigen::Matrix2d A;
      A << d.dot(d), d.dot(v2), d.dot(v2), v2.dot(v2);
      if (std::abs(A.determinant()) > 1e-12 * A(0, 0) * std::max(A(1, 1), 1e-300)) {
        a = (A.inverse() * Eigen::Vector2d(d.dot(chord), v2.dot(chord)))[0];
      } else if (d.dot(chord) > 0) {
        a = 0.5 * chord.squaredNorm() / d.dot(chord);  // parallel tangents: halfway along d
      }
      if (a > 0 && a * d.norm() < 2 * chord.norm()) p1 = p0 + a * d;
      else if (d.dot(chord) > 0) p1 = p0 + (0.5 * chord.norm() / d.norm()) * d;  // keep G1, moderate length
      else kinks_.push_back(s);  // the carried direction points back: restart from the knot, C0 here
      ctrl_.push_back(p1);
      ends_.push_back({p0, p2});
      d = p2 - p1;
    }
  }
  std::vector<int> kinks() const override { return kinks_; }
  void evaluate(double time, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                Eigen::Ref<Eigen::VectorXd> qdd) const override {
    const int s = segmentOf(t_, time);
    const double h = t_[s + 1] - t_[s], u = (time - t_[s]) / h;
    const Eigen::VectorXd &p0 = ends_[s].first, &p2 = ends_[s].second, &p1 = ctrl_[s];
    q = (1 - u) * (1 - u) * p0 + 2 * u * (1 - u) * p1 + u * u * p2;
    qd = (2 / h) * ((1 - u) * (p1 - p0) + u * (p2 - p1));
    qdd = (2 / (h * h)) * (p2 - 2 * p1 + p0);
  }
  const std::vector<Eigen::VectorXd>& middleControlPoints() const { return ctrl_; }

 private:
  std::vector<double> t_;
  std::vector<Eigen::VectorXd> ctrl_;
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> ends_;
  std::vector<int> kinks_;
};

}  // namespace

std::unique_ptr<JointTrajectory> approximate(Method method, const Knots& k) {
  if (k.t.size() < 2) throw std::invalid_argument("a trajectory needs at least 2 knots");
  const int N = static_cast<int>(k.t.size()), n = static_cast<int>(k.q.front().size());
  const std::vector<Eigen::VectorXd> rest(N, Eigen::VectorXd::Zero(n));
  switch (method) {
    case Method::Ptp3: return hermite(method, k, 3, rest, rest);
    case Method::Ptp5: return hermite(method, k, 5, rest, rest);
    case Method::Spline3: return hermite(method, k, 3, clampedSplineVelocities(k), rest);
    case Method::Spline5: return hermite(method, k, 5, k.qd, k.qdd);
    case Method::Bspline2: return std::make_unique<QuadraticBezier>(k);
  }
  throw std::invalid_argument("unknown method");
}

}  // namespace wb::trajectory
