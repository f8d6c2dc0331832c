#include "dynamics/MassMatrix.hpp"

#include "kinematics/ForwardKinematics.hpp"
#include "math/Rotation.hpp"

namespace wb::dynamics {

void massMatrixFromKinematics(const model::RobotModel& m, DynamicsWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> D) noexcept {
  const kinematics::KinematicsWorkspace& k = ws.kin;
  const int n = m.dof();
  // Composite inertias, tip to base: I_c(i) = sum over links l >= i of link l's spatial inertia.
  Matrix6d acc = Matrix6d::Zero();
  for (int i = n - 1; i >= 0; --i) {
    const model::LinkInertia& L = m.links[i + 1];
    const Eigen::Matrix3d& R = k.frames[i + 1].R;
    const Eigen::Vector3d c = k.frames[i + 1].p + R * L.com;
    const Eigen::Matrix3d cx = math::skew(c);
    Eigen::Matrix3d Ic;
    Ic.noalias() = R * L.inertia * R.transpose();
    acc.topLeftCorner<3, 3>() += Ic - L.mass * cx * cx;
    acc.topRightCorner<3, 3>() += L.mass * cx;
    acc.bottomLeftCorner<3, 3>() -= L.mass * cx;
    acc.bottomRightCorner<3, 3>().diagonal().array() += L.mass;
    ws.composite[i] = acc;
  }
  // D_ij = S_i^T I_c(max(i, j)) S_j with S the joint's spatial motion axis at the base origin.
  auto axis = [&](int i) {
    Vector6d s;
    const Eigen::Vector3d& z = k.axisDir[i];
    if (m.joints[i].revolute()) {
      s.head<3>() = z;
      s.tail<3>() = k.axisPoint[i].cross(z);
    } else {
      s.head<3>().setZero();
      s.tail<3>() = z;
    }
    return s;
  };
  for (int j = 0; j < n; ++j) {
    const Vector6d sj = axis(j);
    const Vector6d F = ws.composite[j] * sj;
    for (int i = 0; i <= j; ++i) {
      const double v = axis(i).dot(F);
      D(i, j) = v;
      D(j, i) = v;
    }
  }
}

void massMatrix(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q, DynamicsWorkspace& ws,
                Eigen::Ref<Eigen::MatrixXd> D) noexcept {
  kinematics::forwardKinematics(m, q, ws.kin);
  massMatrixFromKinematics(m, ws, D);
}

}  // namespace wb::dynamics
