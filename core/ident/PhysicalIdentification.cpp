// SPDX-License-Identifier: Apache-2.0
#include "ident/PhysicalIdentification.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <random>
#include <stdexcept>

#include "control/Regressor.hpp"
#include "dynamics/Actuation.hpp"
#include "dynamics/DynamicsWorkspace.hpp"
#include "dynamics/ForwardDynamics.hpp"

namespace wb::ident {

namespace {
/// A Fourier-series trajectory per joint with random coefficients, scaled into the limits.
struct Excitation {
  Eigen::MatrixXd a, b;  // joints x harmonics
  Eigen::VectorXd centre, scale;
  double w = 2 * M_PI * 0.1;
  void at(double t, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const {
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      double p = 0, v = 0, acc = 0;
      for (Eigen::Index k = 0; k < a.cols(); ++k) {
        const double wk = w * static_cast<double>(k + 1), s = std::sin(wk * t), c = std::cos(wk * t);
        p += (a(i, k) * s - b(i, k) * c) / wk;
        v += a(i, k) * c + b(i, k) * s;
        acc += wk * (-a(i, k) * s + b(i, k) * c);
      }
      q[i] = centre[i] + scale[i] * p;
      qd[i] = scale[i] * v;
      qdd[i] = scale[i] * acc;
    }
  }
};

Excitation makeExcitation(const model::RobotModel& m, const PhysicalOptions& o, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Excitation e;
  const int n = m.dof();
  e.a.resize(n, o.harmonics);
  e.b.resize(n, o.harmonics);
  e.centre.resize(n);
  e.scale.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < o.harmonics; ++k) {
      e.a(i, k) = u(rng);
      e.b(i, k) = u(rng);
    }
    // The series' largest position excursion, bounded by the sum of its amplitudes.
    double bound = 0;
    for (int k = 0; k < o.harmonics; ++k) bound += std::hypot(e.a(i, k), e.b(i, k)) / (e.w * (k + 1));
    const auto& l = m.joints[static_cast<std::size_t>(i)].limits;
    double half = 0.5 * (l.max - l.min);
    if (!std::isfinite(half) || half > M_PI) half = M_PI;
    e.centre[i] = std::isfinite(l.min + l.max) ? 0.5 * (l.min + l.max) : 0.0;
    e.scale[i] = o.amplitude * half / bound;
    if (l.velocity > 0) {
      double vb = 0;
      for (int k = 0; k < o.harmonics; ++k) vb += std::hypot(e.a(i, k), e.b(i, k));
      e.scale[i] = std::min(e.scale[i], 0.8 * l.velocity / vb);
    }
  }
  return e;
}

std::string paramName(const model::RobotModel& m, int k, bool actuation) {
  static const char* link[] = {"m", "mcx", "mcy", "mcz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};
  static const char* joint[] = {"armature", "Fv", "Fc"};
  const int nLink = control::Regressor::kPerLink * m.dof();
  if (k < nLink)
    return std::string(link[k % control::Regressor::kPerLink]) + " of link " +
           std::to_string(k / control::Regressor::kPerLink + 1);
  if (actuation) {
    const int j = k - nLink;
    return std::string(joint[j % control::Regressor::kPerJoint]) + " of joint " +
           std::to_string(j / control::Regressor::kPerJoint + 1);
  }
  return "?";
}
}  // namespace

PhysicalResult identifyPhysical(const model::RobotModel& m, const PhysicalOptions& o) {
  if (!(o.duration > 0 && o.dt > 0 && o.duration / o.dt >= 50))
    throw std::invalid_argument("physical identification: want 50 or more samples");
  if (o.harmonics < 1 || o.harmonics > 20) throw std::invalid_argument("physical identification: harmonics must be 1..20");
  if (o.actuation)
    for (const auto& j : m.joints)
      if (!j.motor)
        throw std::invalid_argument("physical identification: actuation needs motor data; joint " + j.name + " has none");
  control::Regressor reg(m, o.actuation);
  dynamics::DynamicsOptions dopt;
  dopt.motors = o.actuation;
  dopt.friction = o.actuation;
  dopt.smoothVelocity = 1e-3;  // as the regressor's Coulomb column
  dynamics::DynamicsWorkspace ws(m);
  const int n = m.dof(), p = reg.parameters();
  std::mt19937 rng(o.seed + 1000);
  std::normal_distribution<double> noise(0.0, o.torqueNoise);

  auto collect = [&](const Excitation& e, Eigen::MatrixXd& W, Eigen::VectorXd& tau, bool noisy) {
    const auto N = static_cast<Eigen::Index>(std::floor(o.duration / o.dt));
    W.resize(N * n, p);
    tau.resize(N * n);
    Eigen::VectorXd q(n), qd(n), qdd(n), t(n);
    Eigen::MatrixXd Y(n, p);
    for (Eigen::Index k = 0; k < N; ++k) {
      e.at(static_cast<double>(k) * o.dt, q, qd, qdd);
      reg.compute(q, qd, qd, qdd, Y);
      W.middleRows(k * n, n) = Y;
      dynamics::inverseDynamicsFull(m, q, qd, qdd, dopt, ws, t);  // the truth, by Newton-Euler
      for (int i = 0; i < n; ++i) tau[k * n + i] = t[i] + (noisy && o.torqueNoise > 0 ? noise(rng) : 0.0);
    }
  };
  Eigen::MatrixXd W, Wv;
  Eigen::VectorXd tau, tauV;
  collect(makeExcitation(m, o, o.seed), W, tau, true);
  collect(makeExcitation(m, o, o.seed + 7), Wv, tauV, false);

  // Base parameters: column-pivoting QR of W (columns scaled to unit norm so that the
  // pivots do not follow the units), rank by a relative tolerance.
  Eigen::VectorXd colNorm = W.colwise().norm().transpose();
  for (Eigen::Index c = 0; c < colNorm.size(); ++c)
    if (colNorm[c] < 1e-12) colNorm[c] = 1;  // a column with no effect at all
  const Eigen::MatrixXd Ws = W * colNorm.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Ws);
  qr.setThreshold(1e-8);
  const int r = static_cast<int>(qr.rank());
  const Eigen::MatrixXd R = qr.matrixR().topLeftCorner(r, p).template triangularView<Eigen::Upper>();
  const auto perm = qr.colsPermutation().indices();
  // In scaled, permuted coordinates: Ws P = Q [R11 R12]; beta_s = x1 + R11^-1 R12 x2.
  const Eigen::MatrixXd R11 = R.leftCols(r).template triangularView<Eigen::Upper>();
  const Eigen::MatrixXd K = R11.template triangularView<Eigen::Upper>().solve(R.rightCols(p - r));
  const Eigen::VectorXd phi = reg.parametersOf(m, dopt);
  Eigen::VectorXd xs(p);  // phi scaled and permuted
  for (int c = 0; c < p; ++c) xs[c] = phi[perm[c]] * colNorm[perm[c]];
  const Eigen::VectorXd betaTrue = xs.head(r) + K * xs.tail(p - r);

  Eigen::MatrixXd W1(W.rows(), r), W1v(Wv.rows(), r);
  for (int c = 0; c < r; ++c) {
    W1.col(c) = Ws.col(perm[c]);
    W1v.col(c) = Wv.col(perm[c]) / colNorm[perm[c]];
  }
  const Eigen::VectorXd beta = W1.colPivHouseholderQr().solve(tau);

  PhysicalResult res;
  res.parameters = p;
  res.baseParameters = r;
  res.samples = static_cast<int>(W.rows() / n);
  // Back to physical units: divide by the pivot column's scale.
  res.estimated.resize(r);
  res.fromFile.resize(r);
  for (int c = 0; c < r; ++c) {
    res.estimated[c] = beta[c] / colNorm[perm[c]];
    res.fromFile[c] = betaTrue[c] / colNorm[perm[c]];
    res.baseNames.push_back(paramName(m, perm[c], o.actuation) +
                            (K.rows() > c && K.row(c).cwiseAbs().maxCoeff() > 1e-9 ? " (+ combination)" : ""));
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(W1);
  const auto& sv = svd.singularValues();
  res.conditionNumber = sv[0] / sv[sv.size() - 1];
  res.validationTorqueRms = std::sqrt(tauV.squaredNorm() / static_cast<double>(tauV.size()));
  res.validationErrorRms = std::sqrt((W1v * beta - tauV).squaredNorm() / static_cast<double>(tauV.size()));
  const double largest = res.fromFile.cwiseAbs().maxCoeff();
  for (int c = 0; c < r; ++c)
    if (std::abs(res.fromFile[c]) > 0.01 * largest)
      res.largestRelativeError = std::max(res.largestRelativeError,
                                          std::abs(res.estimated[c] - res.fromFile[c]) / std::abs(res.fromFile[c]));
  return res;
}

}  // namespace wb::ident
