// SPDX-License-Identifier: Apache-2.0
#include "kinematics/ForwardKinematics.hpp"

#include <cmath>

namespace wb::kinematics {

void forwardKinematics(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q, KinematicsWorkspace& ws,
                       bool linkFrames) noexcept {
  const auto& chain = m.chain.joints;
  math::Transform T;  // the world; joint 0's fixed transform includes the base
  ws.frames[0] = m.base;

  for (int i = 0; i < m.dof(); ++i) {
    const model::CompiledJoint& j = chain[i];
    if (!j.fixedIsRotation) T.p.noalias() += T.R * j.fixed.p;
    if (j.fixedIsXRotation) {  // T.R * Rx(alpha): columns 1 and 2 only
      if (!j.fixedIsTranslation) {
        const Eigen::Vector3d y = T.R.col(1), z = T.R.col(2);
        T.R.col(1) = j.cosAlpha * y + j.sinAlpha * z;
        T.R.col(2) = j.cosAlpha * z - j.sinAlpha * y;
      }
    } else {
      T.R = T.R * j.fixed.R;
    }
    ws.axisPoint[i] = T.p;
    ws.axisDir[i] = T.R.col(2);
    const double v = q[i] + j.offset;
    if (j.revolute) {  // T.R * Rz(v): only the first two columns change
      const double c = std::cos(v), s = std::sin(v);
      const Eigen::Vector3d x = T.R.col(0), y = T.R.col(1);
      T.R.col(0) = c * x + s * y;
      T.R.col(1) = c * y - s * x;
    } else {
      T.p += v * T.R.col(2);
    }
    if (linkFrames) ws.frames[i + 1] = j.postIsIdentity ? T : T * j.post;
  }
  if (m.chain.toolIsTranslation) {
    ws.tool.R = T.R;
    ws.tool.p.noalias() = T.p + T.R * m.chain.tool.p;
  } else {
    ws.tool = T * m.chain.tool;
  }
}

math::Transform toolPose(const model::RobotModel& m, const Eigen::VectorXd& q, bool flange) {
  KinematicsWorkspace ws(m);
  forwardKinematics(m, q, ws);
  return flange ? ws.flange() : ws.tool;
}

}  // namespace wb::kinematics
