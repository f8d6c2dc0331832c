// SPDX-License-Identifier: Apache-2.0
#include "kinematics/SphericalWristIk.hpp"

#include <algorithm>
#include <cmath>

#include "kinematics/ForwardKinematics.hpp"
#include "math/Rotation.hpp"

namespace wb::kinematics {
namespace {

using Eigen::Vector3d;
constexpr double kParallel = 1e-9;

Vector3d rotateAbout(const Vector3d& w, const Vector3d& r, double th, const Vector3d& p) {
  return r + math::axisAngle(w, th) * (p - r);
}

// Subproblem 1: the angle that rotates p about (w, r) onto q (components along w ignored).
double sp1(const Vector3d& w, const Vector3d& r, const Vector3d& p, const Vector3d& q) {
  Vector3d u = p - r, v = q - r;
  u -= w * w.dot(u);
  v -= w * w.dot(v);
  return std::atan2(w.dot(u.cross(v)), u.dot(v));
}

// Subproblem 3: angles rotating p about (w, r) to distance delta from point d. 0, 1 or 2 roots.
int sp3(const Vector3d& w, const Vector3d& r, const Vector3d& p, const Vector3d& d, double delta, double out[2]) {
  Vector3d u = p - r, v = d - r;
  const double hu = w.dot(u), hv = w.dot(v);
  u -= w * hu;
  v -= w * hv;
  const double d2 = delta * delta - (hu - hv) * (hu - hv);
  const double nu = u.norm(), nv = v.norm();
  if (nu < 1e-12 || nv < 1e-12) return 0;
  const double th0 = std::atan2(w.dot(u.cross(v)), u.dot(v));
  double c = (nu * nu + nv * nv - d2) / (2 * nu * nv);
  if (c > 1 + 1e-9 || c < -1 - 1e-9) return 0;
  c = std::clamp(c, -1.0, 1.0);
  const double a = std::acos(c);
  out[0] = th0 - a;
  out[1] = th0 + a;
  return a < 1e-12 ? 1 : 2;
}

// Subproblem 2 (directions): e^(w1 t1) e^(w2 t2) p = q. 0, 1 or 2 (t1, t2) pairs.
int sp2(const Vector3d& w1, const Vector3d& w2, const Vector3d& p, const Vector3d& q, double t1[2], double t2[2]) {
  const double c12 = w1.dot(w2);
  const double den = c12 * c12 - 1;
  const double alpha = (c12 * w2.dot(p) - w1.dot(q)) / den;
  const double beta = (c12 * w1.dot(q) - w2.dot(p)) / den;
  const Vector3d x = w1.cross(w2);
  double g2 = (p.squaredNorm() - alpha * alpha - beta * beta - 2 * alpha * beta * c12) / x.squaredNorm();
  if (g2 < -1e-9) return 0;
  g2 = std::max(0.0, g2);
  const int n = g2 < 1e-24 ? 1 : 2;
  const Vector3d zero = Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    const double g = (k == 0 ? 1 : -1) * std::sqrt(g2);
    const Vector3d z = alpha * w1 + beta * w2 + g * x;
    t2[k] = sp1(w2, zero, p, z);
    t1[k] = sp1(w1, zero, z, q);
  }
  return n;
}

// Choose among v + 2 pi k the value inside [lo, hi] nearest the seed. False if none fits.
bool fitAngle(double v, double lo, double hi, double seed, double& out) {
  bool found = false;
  double best = 0;
  v = math::wrapAngle(v);
  for (int k = -3; k <= 3; ++k) {
    const double c = v + 2 * M_PI * k;
    if (c < lo - 1e-12 || c > hi + 1e-12) continue;
    if (!found || std::abs(c - seed) < std::abs(best - seed)) best = c, found = true;
  }
  out = std::clamp(best, lo, hi);
  if (!found) out = v;
  return found;
}

}  // namespace

std::optional<SphericalWristIk> SphericalWristIk::create(const model::RobotModel& m, std::string* whyNot) {
  auto no = [&](const std::string& why) -> std::optional<SphericalWristIk> {
    if (whyNot) *whyNot = why;
    return std::nullopt;
  };
  if (m.dof() != 6) return no("needs 6 joints, robot has " + std::to_string(m.dof()));
  for (const auto& j : m.joints)
    if (!j.revolute()) return no("joint " + j.name + " is prismatic");
  SphericalWristIk ik(m);
  KinematicsWorkspace ws(m);
  forwardKinematics(m, Eigen::VectorXd::Zero(6), ws);
  for (int i = 0; i < 6; ++i) ik.w_[i] = ws.axisDir[i], ik.r_[i] = ws.axisPoint[i];
  ik.flange0_ = ws.flange();
  if (ik.w_[1].cross(ik.w_[2]).norm() > kParallel) return no("axes 2 and 3 are not parallel");
  if (ik.w_[0].cross(ik.w_[1]).norm() < 1e-6) return no("axes 1 and 2 are parallel");
  if (ik.w_[3].cross(ik.w_[4]).norm() < 1e-6 || ik.w_[4].cross(ik.w_[5]).norm() < 1e-6)
    return no("wrist axes 4-5 or 5-6 are parallel at q = 0");
  // Wrist centre: closest point of axis 4 to axis 5; it must lie on axes 5 and 6 as well.
  const Vector3d n45 = ik.w_[3].cross(ik.w_[4]);
  const Vector3d d = ik.r_[4] - ik.r_[3];
  const double t = d.cross(ik.w_[4]).dot(n45) / n45.squaredNorm();
  ik.wrist0_ = ik.r_[3] + t * ik.w_[3];
  auto distToAxis = [&](int i) { return (ik.wrist0_ - ik.r_[i]).cross(ik.w_[i]).norm(); };
  const double scale = std::max(1.0, ik.wrist0_.norm());
  if (distToAxis(4) > 1e-9 * scale || distToAxis(5) > 1e-9 * scale) return no("the last three axes do not meet in a point");
  // Forward reach direction: perpendicular to axes 1 and 2, pointing to the tool at q = 0.
  Vector3d f = ik.w_[1].cross(ik.w_[0]).normalized();
  if (f.dot(ws.tool.p - ik.r_[0]) < 0) f = -f;
  ik.forward0_ = f;
  return ik;
}

IkResult SphericalWristIk::solve(const math::Transform& target, const Eigen::VectorXd& seed, bool flange) const {
  const model::RobotModel& m = *m_;
  IkResult res;
  res.method = "analytic";
  const math::Transform F = flange ? target : target * m.tool.inverse();
  const Vector3d wristInFlange = flange0_.inverse() * wrist0_;
  const Vector3d Wt = F * wristInFlange;
  const Eigen::Matrix3d Rrel = F.R * flange0_.R.transpose();  // = e^(w1 q1) ... e^(w6 q6)
  const Vector3d& n = w_[1];

  // q1: n . (e^(-w1 q1) Wt) = n . wrist0   ->   A cos q1 + B sin q1 = C
  const Vector3d p = Wt - r_[0];
  const Vector3d ppar = w_[0] * w_[0].dot(p), pperp = p - ppar;
  const double A = n.dot(pperp), B = -n.dot(w_[0].cross(pperp));
  const double C = n.dot(wrist0_) - n.dot(r_[0]) - n.dot(ppar);
  const double rho = std::hypot(A, B);
  double q1s[2];
  int n1 = 0;
  if (rho < 1e-12) {
    q1s[n1++] = seed[0];
    res.message = "shoulder singularity: wrist centre on axis 1, q1 taken from the seed";
  } else if (std::abs(C) <= rho * (1 + 1e-12)) {
    const double phi = std::atan2(B, A), a = std::acos(std::clamp(C / rho, -1.0, 1.0));
    q1s[n1++] = phi + a;
    if (a > 1e-12) q1s[n1++] = phi - a;
  }

  KinematicsWorkspace ws(m);
  double bestResidual = std::numeric_limits<double>::infinity();
  for (int i1 = 0; i1 < n1; ++i1) {
    const double q1 = q1s[i1];
    const Vector3d W1 = rotateAbout(w_[0], r_[0], -q1, Wt);
    double q3s[2];
    const int n3 = sp3(w_[2], r_[2], wrist0_, r_[1], (W1 - r_[1]).norm(), q3s);
    for (int i3 = 0; i3 < n3; ++i3) {
      const double q3 = q3s[i3];
      const Vector3d X = rotateAbout(w_[2], r_[2], q3, wrist0_);
      const double q2 = sp1(w_[1], r_[1], X, W1);
      const Eigen::Matrix3d R123 = math::axisAngle(w_[0], q1) * math::axisAngle(w_[1], q2) * math::axisAngle(w_[2], q3);
      const Eigen::Matrix3d M = R123.transpose() * Rrel;  // = e^(w4 q4) e^(w5 q5) e^(w6 q6)
      double q4s[2], q5s[2];
      const int n45 = sp2(w_[3], w_[4], w_[5], M * w_[5], q4s, q5s);
      for (int k = 0; k < n45; ++k) {
        const Eigen::Matrix3d R45 = math::axisAngle(w_[3], q4s[k]) * math::axisAngle(w_[4], q5s[k]);
        Vector3d v = w_[5].unitOrthogonal();
        const double q6 = sp1(w_[5], Vector3d::Zero(), v, R45.transpose() * M * v);
        const double raw[6] = {q1, q2, q3, q4s[k], q5s[k], q6};

        IkSolution s;
        s.q.resize(6);
        bool inside = true;
        for (int i = 0; i < 6; ++i) inside &= fitAngle(raw[i], m.joints[i].limits.min, m.joints[i].limits.max, seed[i], s.q[i]);
        forwardKinematics(m, s.q, ws);
        const math::Transform& got = flange ? ws.flange() : ws.tool;
        s.positionError = (got.p - target.p).norm();
        s.orientationError = math::rotationLog(target.R * got.R.transpose()).norm();
        const double resid = std::max(s.positionError, s.orientationError);
        if (resid > 1e-7) continue;  // a root lost to round-off at a boundary
        bestResidual = std::min(bestResidual, resid);
        // Labels from the geometry of this solution.
        const Vector3d fwd = math::axisAngle(w_[0], q1) * forward0_;
        s.shoulder = fwd.dot(Wt - ws.axisPoint[0]) >= 0 ? "front" : "back";
        const Vector3d S = ws.axisPoint[1], E = ws.axisPoint[2];
        const Vector3d sw = (Wt - S).normalized(), n1ax = ws.axisDir[1];
        Vector3d up = w_[0] - sw * sw.dot(w_[0]) - n1ax * n1ax.dot(w_[0]);
        if (up.norm() < 1e-6) up = fwd;
        s.elbow = (E - S).dot(up) >= 0 ? "up" : "down";
        s.wrist = std::sin(s.q[4]) >= 0 ? "noflip" : "flip";  // the sign of q5 modulo 2 pi
        auto& list = inside ? res.solutions : res.outsideLimits;
        const bool dup = std::any_of(list.begin(), list.end(),
                                     [&](const IkSolution& o) { return (o.q - s.q).cwiseAbs().maxCoeff() < 1e-9; });
        if (!dup) list.push_back(s);
      }
    }
  }
  auto bySeed = [&](const IkSolution& a, const IkSolution& b) { return (a.q - seed).norm() < (b.q - seed).norm(); };
  std::sort(res.solutions.begin(), res.solutions.end(), bySeed);
  std::sort(res.outsideLimits.begin(), res.outsideLimits.end(), bySeed);
  res.reachable = !res.solutions.empty();
  res.residual = std::isfinite(bestResidual) ? bestResidual : 0.0;
  if (res.solutions.empty() && res.outsideLimits.empty()) {
    res.message = "pose is out of reach";
  } else if (res.solutions.empty()) {
    res.message = std::to_string(res.outsideLimits.size()) + " solution(s) exist but all violate joint limits";
  }
  return res;
}

}  // namespace wb::kinematics
