#include "kinematics/ForwardKinematics.hpp"

#include <cmath>

namespace wb::kinematics {

void forwardKinematics(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                       KinematicsWorkspace& ws) noexcept {
  math::Transform T = m.base;
  ws.frames[0] = T;
  for (int i = 0; i < m.dof(); ++i) {
    const model::Joint& j = m.joints[i];
    // Into the joint's frame, whose z is the joint axis (see Joint::prepare).
    if (j.preZIsTranslation) T.p.noalias() += T.R * j.preZ.p;
    else T = T * j.preZ;
    ws.axisPoint[i] = T.p;
    ws.axisDir[i] = T.R.col(2);
    const double v = q[i] + j.offset;
    if (j.revolute()) {  // T.R * Rz(v): only the first two columns change
      const double c = std::cos(v), s = std::sin(v);
      const Eigen::Vector3d x = T.R.col(0), y = T.R.col(1);
      T.R.col(0) = c * x + s * y;
      T.R.col(1) = c * y - s * x;
    } else {
      T.p += v * T.R.col(2);
    }
    if (!j.postZIsIdentity) T = T * j.postZ;
    ws.frames[i + 1] = T;
  }
  ws.tool = T * m.tool;
}

math::Transform toolPose(const model::RobotModel& m, const Eigen::VectorXd& q, bool flange) {
  KinematicsWorkspace ws(m);
  forwardKinematics(m, q, ws);
  return flange ? ws.flange() : ws.tool;
}

}  // namespace wb::kinematics
