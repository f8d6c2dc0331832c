// SPDX-License-Identifier: Apache-2.0
#include "dynamics/DynamicsDerivatives.hpp"

#include <cmath>

#include "dynamics/ForwardDynamics.hpp"
#include "dynamics/MassMatrix.hpp"
#include "dynamics/NewtonEuler.hpp"
#include "dynamics/RelativeTransforms.hpp"

namespace wb::dynamics {

namespace {
Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}
}  // namespace

DerivativesWorkspace::DerivativesWorkspace(const model::RobotModel& m)
    : dyn(m), n(m.dof()), Tw(3, 2 * n), Tdw(3, 2 * n), Ta(3, 2 * n), Tap(3, 2 * n), Twl(3, 2 * n), Twxz(3, 2 * n),
      Tac(3, 2 * n), Ttmp(3, 2 * n), Tf(3, 2 * n), Tnm(3, 2 * n), Tfc(3, 2 * n), TF(n, Eigen::Matrix<double, 3, Eigen::Dynamic>(3, 2 * n)),
      TM(n, Eigen::Matrix<double, 3, Eigen::Dynamic>(3, 2 * n)), dtau(n, 2 * n), qdd(n), dissipative(n) {}

// The recursion of NewtonEuler.cpp, line by line, with each quantity's tangent beside it. A
// rotation into a revolute joint's frame, X' = R^T X with R = F Rz(q_i), adds X' x e_z along q_i;
// a prismatic joint's offset p moves along its axis.
void inverseDynamicsDerivatives(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                                const Eigen::Vector3d& gravity, DerivativesWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> dtauDq,
                                Eigen::Ref<Eigen::MatrixXd> dtauDqd, Eigen::VectorXd* tau) noexcept {
  const int n = m.dof();
  DynamicsWorkspace& d = ws.dyn;
  relativeTransforms(m, q, d);
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), dw = Eigen::Vector3d::Zero(), a = -gravity;
  ws.Tw.setZero(), ws.Tdw.setZero(), ws.Ta.setZero();
  for (int i = 0; i < n; ++i) {
    const model::CompiledJoint& j = m.chain.joints[i];
    const Eigen::Matrix3d& R = d.relR[i];
    const Eigen::Vector3d& p = d.relP[i];
    const Eigen::Vector3d wp = w.cross(p);
    const Eigen::Vector3d ap = a + dw.cross(p) + w.cross(wp);
    ws.Tap = ws.Ta;
    ws.Tap.noalias() -= skew(p) * ws.Tdw;
    ws.Tap.noalias() -= (skew(wp) + skew(w) * skew(p)) * ws.Tw;
    if (!j.revolute) {  // p = p0 + q_i e, e the axis in the parent frame
      const Eigen::Vector3d e = j.fixed.R.col(2);
      ws.Tap.col(i) += dw.cross(e) + w.cross(w.cross(e));
    }
    const Eigen::Vector3d wl = R.transpose() * w;
    const Eigen::Vector3d dwl = R.transpose() * dw;
    const Eigen::Vector3d al = R.transpose() * ap;
    ws.Twl.noalias() = R.transpose() * ws.Tw;
    ws.Ttmp.noalias() = R.transpose() * ws.Tdw;  // through a scratch: a product in place would allocate
    ws.Tdw = ws.Ttmp;
    ws.Ta.noalias() = R.transpose() * ws.Tap;
    if (j.revolute) {
      const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();
      ws.Twl.col(i) += wl.cross(ez);
      ws.Tdw.col(i) += dwl.cross(ez);
      ws.Ta.col(i) += al.cross(ez);
    }
    const Eigen::Vector3d wxz(wl.y(), -wl.x(), 0.0);
    ws.Twxz.row(0) = ws.Twl.row(1);
    ws.Twxz.row(1) = -ws.Twl.row(0);
    ws.Twxz.row(2).setZero();
    w = wl, dw = dwl, a = al;
    ws.Tw = ws.Twl;
    if (j.revolute) {
      w.z() += qd[i];
      dw += qd[i] * wxz;
      dw.z() += qdd[i];
      ws.Tw(2, n + i) += 1.0;
      ws.Tdw += qd[i] * ws.Twxz;
      ws.Tdw.col(n + i) += wxz;
    } else {
      a += 2.0 * qd[i] * wxz;
      a.z() += qdd[i];
      ws.Ta += (2.0 * qd[i]) * ws.Twxz;
      ws.Ta.col(n + i) += 2.0 * wxz;
    }
    const Eigen::Vector3d& c = j.com;
    const Eigen::Vector3d wc = w.cross(c);
    const Eigen::Vector3d ac = a + dw.cross(c) + w.cross(wc);
    ws.Tac = ws.Ta;
    ws.Tac.noalias() -= skew(c) * ws.Tdw;
    ws.Tac.noalias() -= (skew(wc) + skew(w) * skew(c)) * ws.Tw;
    const Eigen::Vector3d F = j.mass * ac;
    const Eigen::Vector3d Iw = j.inertia * w;
    d.force[i] = F;
    d.moment[i] = j.inertia * dw + w.cross(Iw) + c.cross(F);
    ws.TF[i] = j.mass * ws.Tac;
    ws.TM[i].noalias() = j.inertia * ws.Tdw;
    ws.TM[i].noalias() += (skew(w) * j.inertia - skew(Iw)) * ws.Tw;
    ws.TM[i].noalias() += skew(c) * ws.TF[i];
  }
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), nm = Eigen::Vector3d::Zero();
  ws.Tf.setZero(), ws.Tnm.setZero();
  for (int i = n - 1; i >= 0; --i) {
    if (i + 1 < n) {
      const model::CompiledJoint& jc = m.chain.joints[i + 1];
      const Eigen::Matrix3d& R = d.relR[i + 1];
      const Eigen::Vector3d& p = d.relP[i + 1];
      const Eigen::Vector3d fc = R * f;
      ws.Tfc.noalias() = R * ws.Tf;
      ws.Ttmp.noalias() = R * ws.Tnm;
      ws.Tnm = ws.Ttmp;
      if (jc.revolute) {  // d(R X)/dq = R (e_z x X)
        ws.Tfc.col(i + 1) += R * Eigen::Vector3d::UnitZ().cross(f);
        ws.Tnm.col(i + 1) += R * Eigen::Vector3d::UnitZ().cross(nm);
      }
      ws.Tnm.noalias() += skew(p) * ws.Tfc;
      if (!jc.revolute) ws.Tnm.col(i + 1) += jc.fixed.R.col(2).cross(fc);
      nm = R * nm + p.cross(fc);
      f = fc;
      ws.Tf = ws.Tfc;
    }
    f += d.force[i];
    nm += d.moment[i];
    ws.Tf += ws.TF[i];
    ws.Tnm += ws.TM[i];
    const bool rev = m.chain.joints[i].revolute;
    if (tau) (*tau)[i] = rev ? nm.z() : f.z();
    ws.dtau.row(i) = rev ? ws.Tnm.row(2) : ws.Tf.row(2);
  }
  dtauDq = ws.dtau.leftCols(n);
  dtauDqd = ws.dtau.rightCols(n);
}

bool forwardDynamicsDerivatives(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& tau,
                                const DynamicsOptions& opt, DerivativesWorkspace& ws, Eigen::Ref<Eigen::VectorXd> qdd,
                                Eigen::Ref<Eigen::MatrixXd> dqddDq, Eigen::Ref<Eigen::MatrixXd> dqddDqd,
                                Eigen::Ref<Eigen::MatrixXd> dqddDtau) noexcept {
  const int n = m.dof();
  if (!forwardDynamics(m, q, qd, tau, opt, ws.dyn, ws.qdd)) return false;  // leaves D's Cholesky in ws.dyn.llt
  qdd = ws.qdd;
  inverseDynamicsDerivatives(m, q, qd, ws.qdd, m.gravity, ws, dqddDq, dqddDqd);
  if (opt.motors || opt.friction)  // the dissipative torque's slope along qd (diagonal)
    for (int i = 0; i < n; ++i) {
      const auto& mo = m.joints[i].motor;
      if (!mo) continue;
      double s = 0;
      if (opt.friction) {
        s += mo->viscousFriction;
        if (opt.smoothVelocity > 0) {
          const double th = std::tanh(qd[i] / opt.smoothVelocity);
          s += mo->coulombFriction * (1 - th * th) / opt.smoothVelocity;
        }
      }
      if (opt.motors) s += mo->gearRatio * mo->gearRatio * mo->damping;
      dqddDqd(i, i) += s;
    }
  // D qdd = tau - h: d qdd = D^-1 (d tau - d h) = -D^-1 d tau_ID (tau_ID is h + D qdd).
  ws.dyn.llt.solveInPlace(dqddDq);
  ws.dyn.llt.solveInPlace(dqddDqd);
  dqddDq = -dqddDq;
  dqddDqd = -dqddDqd;
  dqddDtau.setIdentity();
  ws.dyn.llt.solveInPlace(dqddDtau);
  return true;
}

}  // namespace wb::dynamics
