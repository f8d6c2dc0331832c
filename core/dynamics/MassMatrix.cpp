// SPDX-License-Identifier: Apache-2.0
#include "dynamics/MassMatrix.hpp"

#include "dynamics/RelativeTransforms.hpp"

namespace wb::dynamics {

void massMatrixFromRelative(const model::RobotModel& m, DynamicsWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> D) noexcept {
  const int n = m.dof();
  // Composite body of links i..n-1 in frame i: mass, first moment h = m c, rotational inertia
  // about the origin. Moving a body by (R, p): h' = R h + m p and
  // I' = R I R^T + 2 (p.h') I3 - h' p^T - p h'^T - m p p^T + ... (parallel axis about the new origin).
  for (int i = n - 1; i >= 0; --i) {
    const model::CompiledJoint& j = m.chain.joints[i];
    double M = j.mass;
    Eigen::Vector3d h = j.firstMoment;
    Eigen::Matrix3d I = j.inertiaOrigin;
    if (i + 1 < n) {
      const Eigen::Matrix3d& R = ws.relR[i + 1];
      const Eigen::Vector3d& p = ws.relP[i + 1];
      const double Mc = ws.compMass[i + 1];
      const Eigen::Vector3d hr = R * ws.compH[i + 1];
      Eigen::Matrix3d Ir;
      Ir.noalias() = R * ws.compI[i + 1] * R.transpose();
      const Eigen::Matrix3d cross = hr * p.transpose();
      Ir += (2.0 * p.dot(hr) + Mc * p.squaredNorm()) * Eigen::Matrix3d::Identity() - cross - cross.transpose() -
            Mc * p * p.transpose();
      M += Mc;
      h += hr + Mc * p;
      I += Ir;
    }
    ws.compMass[i] = M;
    ws.compH[i] = h;
    ws.compI[i] = I;
  }
  // Column j: the momentum of composite j moving with unit qd_j, carried down to every ancestor.
  for (int jn = 0; jn < n; ++jn) {
    const Eigen::Vector3d& h = ws.compH[jn];
    Eigen::Vector3d L, H;
    if (m.chain.joints[jn].revolute) {
      L = Eigen::Vector3d(-h.y(), h.x(), 0.0);  // e_z x h
      H = ws.compI[jn].col(2);
    } else {
      L = Eigen::Vector3d(0, 0, ws.compMass[jn]);
      H = Eigen::Vector3d(h.y(), -h.x(), 0.0);  // h x e_z
    }
    D(jn, jn) = m.chain.joints[jn].revolute ? H.z() : L.z();
    for (int i = jn - 1; i >= 0; --i) {
      const Eigen::Matrix3d& R = ws.relR[i + 1];
      const Eigen::Vector3d Lp = R * L;
      H = R * H + ws.relP[i + 1].cross(Lp);
      L = Lp;
      const double v = m.chain.joints[i].revolute ? H.z() : L.z();
      D(i, jn) = v;
      D(jn, i) = v;
    }
  }
}

void massMatrix(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q, DynamicsWorkspace& ws,
                Eigen::Ref<Eigen::MatrixXd> D) noexcept {
  relativeTransforms(m, q, ws);
  massMatrixFromRelative(m, ws, D);
}

}  // namespace wb::dynamics
