// SPDX-License-Identifier: Apache-2.0
#include "kinematics/Jacobian.hpp"

#include <Eigen/LU>
#include <cmath>

#include "math/Rotation.hpp"

namespace wb::kinematics {

void geometricJacobian(const model::RobotModel& m, const KinematicsWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> J,
                       bool flange) noexcept {
  const Eigen::Vector3d& pe = flange ? ws.flange().p : ws.tool.p;
  for (int i = 0; i < m.dof(); ++i) {
    const Eigen::Vector3d& z = ws.axisDir[i];
    if (m.joints[i].revolute()) {
      J.block<3, 1>(0, i) = z.cross(pe - ws.axisPoint[i]);
      J.block<3, 1>(3, i) = z;
    } else {
      J.block<3, 1>(0, i) = z;
      J.block<3, 1>(3, i).setZero();
    }
  }
}

bool analyticJacobian(const model::RobotModel& m, const KinematicsWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> Ja,
                      bool flange) noexcept {
  geometricJacobian(m, ws, Ja, flange);
  const Eigen::Vector3d rpy = math::rotationToRpy(flange ? ws.flange().R : ws.tool.R);
  if (std::abs(std::cos(rpy.y())) < 1e-9) return false;
  const Eigen::Matrix3d Einv = math::rpyRateToOmega(rpy).inverse();
  for (int i = 0; i < m.dof(); ++i) {
    const Eigen::Vector3d w = Ja.block<3, 1>(3, i);
    Ja.block<3, 1>(3, i) = Einv * w;
  }
  return true;
}

}  // namespace wb::kinematics
