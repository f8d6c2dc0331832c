#include "dynamics/NewtonEuler.hpp"

#include "kinematics/ForwardKinematics.hpp"

namespace wb::dynamics {

void inverseDynamics(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                     const Eigen::Vector3d& gravity, DynamicsWorkspace& ws, Eigen::Ref<Eigen::VectorXd> tau,
                     const Wrench* external) noexcept {
  kinematics::KinematicsWorkspace& k = ws.kin;
  kinematics::forwardKinematics(m, q, k);
  const int n = m.dof();
  // Forward pass in the base frame. The base "accelerates upwards" by -gravity, which puts
  // gravity into every link's acceleration at no extra cost.
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), dw = Eigen::Vector3d::Zero(), a = -gravity;
  Eigen::Vector3d o = k.frames[0].p;  // origin of the previous link
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& z = k.axisDir[i];
    const Eigen::Vector3d& oi = k.frames[i + 1].p;
    if (m.joints[i].revolute()) {
      // Point on the axis, fixed in the previous link; then the new link turns about it.
      const Eigen::Vector3d rp = k.axisPoint[i] - o;
      const Eigen::Vector3d ap = a + dw.cross(rp) + w.cross(w.cross(rp));
      dw += qdd[i] * z + qd[i] * w.cross(z);
      w += qd[i] * z;
      const Eigen::Vector3d r = oi - k.axisPoint[i];
      a = ap + dw.cross(r) + w.cross(w.cross(r));
    } else {
      const Eigen::Vector3d r = oi - o;
      a += dw.cross(r) + w.cross(w.cross(r)) + 2.0 * qd[i] * w.cross(z) + qdd[i] * z;
    }
    o = oi;
    const model::LinkInertia& L = m.links[i + 1];
    const Eigen::Matrix3d& R = k.frames[i + 1].R;
    const Eigen::Vector3d c = oi + R * L.com;
    ws.com[i] = c;
    const Eigen::Vector3d rc = c - oi;
    const Eigen::Vector3d ac = a + dw.cross(rc) + w.cross(w.cross(rc));
    Eigen::Matrix3d Iw;
    Iw.noalias() = R * L.inertia * R.transpose();
    ws.force[i] = L.mass * ac;
    ws.moment[i] = Iw * dw + w.cross(Iw * w);  // about the centre of mass
  }
  // Backward pass: the wrench each joint transmits, moments about the joint's axis point.
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), nm = Eigen::Vector3d::Zero(), pNext = k.tool.p;
  if (external) {
    f = -external->force;
    nm = -external->moment;
  }
  for (int i = n - 1; i >= 0; --i) {
    const Eigen::Vector3d& p = k.axisPoint[i];
    nm += (pNext - p).cross(f) + ws.moment[i] + (ws.com[i] - p).cross(ws.force[i]);
    f += ws.force[i];
    pNext = p;
    tau[i] = m.joints[i].revolute() ? k.axisDir[i].dot(nm) : k.axisDir[i].dot(f);
  }
}

void gravityTorque(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q, DynamicsWorkspace& ws,
                   Eigen::Ref<Eigen::VectorXd> g) noexcept {
  ws.tmp.setZero();
  inverseDynamics(m, q, ws.tmp, ws.tmp, m.gravity, ws, g);
}

void coriolisVector(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& qd, DynamicsWorkspace& ws,
                    Eigen::Ref<Eigen::VectorXd> c) noexcept {
  ws.tmp.setZero();
  inverseDynamics(m, q, qd, ws.tmp, Eigen::Vector3d::Zero(), ws, c);
}

}  // namespace wb::dynamics
