// SPDX-License-Identifier: Apache-2.0
#include "kinematics/BiasAcceleration.hpp"

#include <Eigen/Geometry>

namespace wb::kinematics {

// d/dt of each Jacobian column times qd_i. Revolute: z_i' x (p - p_i) + z_i x (p' - p_i');
// prismatic: z_i'; angular: z_i' with z_i' = w_(i-1) x z_i (the axis turns with the links before it).
Eigen::Matrix<double, 6, 1> toolBiasAcceleration(const model::RobotModel& m, const KinematicsWorkspace& k,
                                                 const Eigen::Ref<const Eigen::VectorXd>& qd) noexcept {
  const int n = m.dof();
  auto pointVelocityColumn = [&](int j, const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return m.joints[j].revolute() ? Eigen::Vector3d(k.axisDir[j].cross(p - k.axisPoint[j])) : k.axisDir[j];
  };
  Eigen::Vector3d vTool = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero(), lin = Eigen::Vector3d::Zero(),
                  ang = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) vTool += qd[i] * pointVelocityColumn(i, k.tool.p);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& z = k.axisDir[i];
    Eigen::Vector3d vp = Eigen::Vector3d::Zero();  // velocity of the axis point, fixed in link i-1
    for (int j = 0; j < i; ++j) vp += qd[j] * pointVelocityColumn(j, k.axisPoint[i]);
    const Eigen::Vector3d zd = w.cross(z);
    if (m.joints[i].revolute()) {
      lin += qd[i] * (zd.cross(k.tool.p - k.axisPoint[i]) + z.cross(vTool - vp));
      ang += qd[i] * zd;
      w += qd[i] * z;
    } else {
      lin += qd[i] * zd;
    }
  }
  Eigen::Matrix<double, 6, 1> b;
  b << lin, ang;
  return b;
}

}  // namespace wb::kinematics
