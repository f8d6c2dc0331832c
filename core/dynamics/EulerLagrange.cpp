// SPDX-License-Identifier: Apache-2.0
#include "dynamics/EulerLagrange.hpp"

#include "kinematics/ForwardKinematics.hpp"
#include "math/Rotation.hpp"

namespace wb::dynamics {
namespace {

// Accumulate into D: s * A^T B (+ its transpose when symmetric pairs are wanted), coefficient-wise
// so that nothing allocates.
void addAtB(Eigen::Ref<Eigen::MatrixXd> D, double s, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const int n = static_cast<int>(D.rows());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) D(i, j) += s * A.col(i).dot(B.col(j));
}
void addAtMB(Eigen::Ref<Eigen::MatrixXd> D, const Eigen::MatrixXd& A, const Eigen::Matrix3d& M, const Eigen::MatrixXd& B) {
  const int n = static_cast<int>(D.rows());
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d MBj = M * B.col(j).head<3>();
    for (int i = 0; i < n; ++i) D(i, j) += A.col(i).head<3>().dot(MBj);
  }
}

}  // namespace

void linkJacobians(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q, DynamicsWorkspace& ws) noexcept {
  kinematics::KinematicsWorkspace& k = ws.kin;
  kinematics::forwardKinematics(m, q, k);
  const int n = m.dof();
  for (int l = 0; l < n; ++l) {
    const Eigen::Matrix3d& R = k.frames[l + 1].R;
    ws.com[l] = k.frames[l + 1].p + R * m.links[l + 1].com;
    ws.Iwl[l].noalias() = R * m.links[l + 1].inertia * R.transpose();
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
      if (i <= l) {
        const Eigen::Vector3d& z = k.axisDir[i];
        if (m.joints[i].revolute()) {
          v = z.cross(ws.com[l] - k.axisPoint[i]);
          w = z;
        } else {
          v = z;
        }
      }
      ws.Jv[l].col(i) = v;
      ws.Jw[l].col(i) = w;
    }
  }
}

void massMatrixLagrange(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q, DynamicsWorkspace& ws,
                        Eigen::Ref<Eigen::MatrixXd> D) noexcept {
  linkJacobians(m, q, ws);
  D.setZero();
  for (int l = 0; l < m.dof(); ++l) {
    addAtB(D, m.links[l + 1].mass, ws.Jv[l], ws.Jv[l]);
    addAtMB(D, ws.Jw[l], ws.Iwl[l], ws.Jw[l]);
  }
}

void gravityLagrange(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q, DynamicsWorkspace& ws,
                     Eigen::Ref<Eigen::VectorXd> g) noexcept {
  linkJacobians(m, q, ws);
  g.setZero();
  for (int l = 0; l < m.dof(); ++l)
    for (int i = 0; i < m.dof(); ++i) g[i] -= m.links[l + 1].mass * ws.Jv[l].col(i).dot(m.gravity);
}

void massMatrixDerivatives(const model::RobotModel& m, DynamicsWorkspace& ws) noexcept {
  const kinematics::KinematicsWorkspace& K = ws.kin;
  const int n = m.dof();
  const auto& P = K.axisPoint;
  const auto& Z = K.axisDir;
  for (int k = 0; k < n; ++k) {
    Eigen::MatrixXd& dD = ws.dD[k];
    dD.setZero();
    const bool revK = m.joints[k].revolute();
    for (int l = k; l < n; ++l) {  // links before joint k do not move with q_k
      const Eigen::Vector3d& c = ws.com[l];
      const Eigen::Vector3d dc = revK ? Eigen::Vector3d(Z[k].cross(c - P[k])) : Z[k];
      for (int i = 0; i < n; ++i) {
        Eigen::Vector3d dv = Eigen::Vector3d::Zero(), dw = Eigen::Vector3d::Zero();
        if (i <= l) {
          const Eigen::Vector3d dz = (revK && k < i) ? Eigen::Vector3d(Z[k].cross(Z[i])) : Eigen::Vector3d::Zero();
          const Eigen::Vector3d dp = k < i ? (revK ? Eigen::Vector3d(Z[k].cross(P[i] - P[k])) : Z[k]) : Eigen::Vector3d::Zero();
          if (m.joints[i].revolute()) {
            dv = dz.cross(c - P[i]) + Z[i].cross(dc - dp);
            dw = dz;
          } else {
            dv = dz;
          }
        }
        ws.dJv.col(i) = dv;
        ws.dJw.col(i) = dw;
      }
      const double mass = m.links[l + 1].mass;
      addAtB(dD, mass, ws.dJv, ws.Jv[l]);
      addAtB(dD, mass, ws.Jv[l], ws.dJv);
      addAtMB(dD, ws.dJw, ws.Iwl[l], ws.Jw[l]);
      addAtMB(dD, ws.Jw[l], ws.Iwl[l], ws.dJw);
      if (revK) {
        const Eigen::Matrix3d zx = math::skew(Z[k]);
        const Eigen::Matrix3d dI = zx * ws.Iwl[l] - ws.Iwl[l] * zx;
        addAtMB(dD, ws.Jw[l], dI, ws.Jw[l]);
      }
    }
  }
}

void coriolisMatrix(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& qd, DynamicsWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> C) noexcept {
  linkJacobians(m, q, ws);
  massMatrixDerivatives(m, ws);
  const int n = m.dof();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) {
      double s = 0;
      for (int i = 0; i < n; ++i) s += 0.5 * (ws.dD[i](k, j) + ws.dD[j](k, i) - ws.dD[k](i, j)) * qd[i];
      C(k, j) = s;
    }
}

void massMatrixRate(const DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& qd,
                    Eigen::Ref<Eigen::MatrixXd> Ddot) noexcept {
  Ddot.setZero();
  for (int k = 0; k < ws.n; ++k) Ddot += qd[k] * ws.dD[k];
}

void inverseDynamicsLagrange(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                             const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                             DynamicsWorkspace& ws, Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  coriolisMatrix(m, q, qd, ws, ws.D);  // C into ws.D for the moment
  tau.noalias() = ws.D * qd;
  massMatrixLagrange(m, q, ws, ws.D);
  tau.noalias() += ws.D * qdd;
  for (int l = 0; l < m.dof(); ++l)
    for (int i = 0; i < m.dof(); ++i) tau[i] -= m.links[l + 1].mass * ws.Jv[l].col(i).dot(m.gravity);
}

}  // namespace wb::dynamics
