// SPDX-License-Identifier: Apache-2.0
#include "dynamics/NewtonEuler.hpp"

#include "dynamics/RelativeTransforms.hpp"
#include "kinematics/ForwardKinematics.hpp"

namespace wb::dynamics {

// Local-frame recursive Newton-Euler: every quantity of link i in its own motion frame (z =
// joint axis, origin on it), so link inertias stay constant and each step is one rotation.
void inverseDynamics(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                     const Eigen::Vector3d& gravity, DynamicsWorkspace& ws, Eigen::Ref<Eigen::VectorXd> tau,
                     const Wrench* external) noexcept {
  const int n = m.dof();
  relativeTransforms(m, q, ws);
  // The root "accelerates upwards" by -gravity: gravity reaches every link at no extra cost.
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), dw = Eigen::Vector3d::Zero(), a = -gravity;
  for (int i = 0; i < n; ++i) {
    const model::CompiledJoint& j = m.chain.joints[i];
    const Eigen::Matrix3d& R = ws.relR[i];
    const Eigen::Vector3d& p = ws.relP[i];
    const Eigen::Vector3d ap = a + dw.cross(p) + w.cross(w.cross(p));  // this origin, as a point of the parent
    const Eigen::Vector3d wl = R.transpose() * w;
    dw = R.transpose() * dw;
    a = R.transpose() * ap;
    const Eigen::Vector3d wxz(wl.y(), -wl.x(), 0.0);  // wl x e_z
    if (j.revolute) {
      w = wl;
      w.z() += qd[i];
      dw += qd[i] * wxz;
      dw.z() += qdd[i];
    } else {
      w = wl;
      a += 2.0 * qd[i] * wxz;
      a.z() += qdd[i];
    }
    const Eigen::Vector3d& c = j.com;
    const Eigen::Vector3d ac = a + dw.cross(c) + w.cross(w.cross(c));
    const Eigen::Vector3d F = j.mass * ac;
    const Eigen::Vector3d Iw = j.inertia * w;
    ws.force[i] = F;
    ws.moment[i] = j.inertia * dw + w.cross(Iw) + c.cross(F);  // about this frame's origin
  }
  // Backward: the wrench joint i transmits, in frame i, moments about its origin (on the axis).
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), nm = Eigen::Vector3d::Zero();
  if (external && n > 0) {
    kinematics::forwardKinematics(m, q, ws.kin, false);
    const Eigen::Matrix3d Rw = ws.kin.tool.R * m.chain.tool.R.transpose();  // the last motion frame
    f = -(Rw.transpose() * external->force);
    nm = -(Rw.transpose() * external->moment) + m.chain.tool.p.cross(f);
  }
  for (int i = n - 1; i >= 0; --i) {
    if (i + 1 < n) {  // bring the child's wrench into this frame
      const Eigen::Matrix3d& R = ws.relR[i + 1];
      const Eigen::Vector3d fc = R * f;
      nm = R * nm + ws.relP[i + 1].cross(fc);
      f = fc;
    }
    f += ws.force[i];
    nm += ws.moment[i];
    tau[i] = m.chain.joints[i].revolute ? nm.z() : f.z();
  }
}

void gravityTorque(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q, DynamicsWorkspace& ws,
                   Eigen::Ref<Eigen::VectorXd> g) noexcept {
  ws.tmp.setZero();
  inverseDynamics(m, q, ws.tmp, ws.tmp, m.gravity, ws, g);
}

void coriolisVector(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& qd, DynamicsWorkspace& ws, Eigen::Ref<Eigen::VectorXd> c) noexcept {
  ws.tmp.setZero();
  inverseDynamics(m, q, qd, ws.tmp, Eigen::Vector3d::Zero(), ws, c);
}

}  // namespace wb::dynamics
