#include "model/RobotModel.hpp"

#include <algorithm>

namespace wb::model {

const char* conventionName(Convention c) {
  switch (c) {
    case Convention::StandardDH: return "dh";
    case Convention::ModifiedDH: return "mdh";
    case Convention::AxisOffset: return "axis_offset";
  }
  return "?";
}

Eigen::VectorXd RobotModel::clampToLimits(const Eigen::VectorXd& q) const {
  Eigen::VectorXd out = q;
  for (int i = 0; i < dof(); ++i) out[i] = std::clamp(q[i], joints[i].limits.min, joints[i].limits.max);
  return out;
}

int RobotModel::firstJointOutsideLimits(const Eigen::VectorXd& q, double tol) const {
  for (int i = 0; i < dof(); ++i)
    if (q[i] < joints[i].limits.min - tol || q[i] > joints[i].limits.max + tol) return i;
  return -1;
}

Eigen::VectorXd RobotModel::homeConfiguration() const {
  Eigen::VectorXd q(dof());
  for (int i = 0; i < dof(); ++i) {
    const auto& l = joints[i].limits;
    q[i] = (l.min <= 0 && 0 <= l.max) ? 0.0 : 0.5 * (l.min + l.max);
  }
  return q;
}

}  // namespace wb::model
