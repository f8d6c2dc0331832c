// SPDX-License-Identifier: Apache-2.0
#pragma once
#include "dynamics/DynamicsWorkspace.hpp"

namespace wb::dynamics {

/// ws.relR / ws.relP: each joint's motion frame in its parent's, for configuration q. This is
/// all the geometry the local-frame algorithms (Newton-Euler, composite bodies) need.
inline void relativeTransforms(const model::RobotModel& m, const Eigen::Ref<const Eigen::VectorXd>& q,
                               DynamicsWorkspace& ws) noexcept {
  for (int i = 0; i < m.dof(); ++i) {
    const model::CompiledJoint& j = m.chain.joints[i];
    const double v = q[i] + j.offset;
    Eigen::Matrix3d& R = ws.relR[i];
    if (j.revolute) {  // R = F Rz(v)
      const double c = std::cos(v), s = std::sin(v);
      R.col(0) = c * j.fixed.R.col(0) + s * j.fixed.R.col(1);
      R.col(1) = c * j.fixed.R.col(1) - s * j.fixed.R.col(0);
      R.col(2) = j.fixed.R.col(2);
      ws.relP[i] = j.fixed.p;
    } else {
      R = j.fixed.R;
      ws.relP[i] = j.fixed.p + v * j.fixed.R.col(2);
    }
  }
}

}  // namespace wb::dynamics
