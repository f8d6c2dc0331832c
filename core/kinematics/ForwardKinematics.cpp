#include "kinematics/ForwardKinematics.hpp"

#include "math/Rotation.hpp"

namespace wb::kinematics {

void forwardKinematics(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                       KinematicsWorkspace& ws) noexcept {
  math::Transform T = m.base;
  ws.frames[0] = T;
  for (int i = 0; i < m.dof(); ++i) {
    const model::Joint& j = m.joints[i];
    T = T * j.pre;
    ws.axisPoint[i] = T.p;
    ws.axisDir[i].noalias() = T.R * j.axis;
    const double v = q[i] + j.offset;
    math::Transform motion;
    if (j.revolute()) motion.R = math::axisAngle(j.axis, v);
    else motion.p = j.axis * v;
    T = T * motion * j.post;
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
