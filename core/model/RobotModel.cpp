// SPDX-License-Identifier: Apache-2.0
#include "model/RobotModel.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace wb::model {

void Joint::prepare() {
  axis.normalize();
  math::Transform C;
  if (axis.z() > 1 - 1e-15) C.R.setIdentity();
  else if (axis.z() < -1 + 1e-15) C.R = Eigen::Vector3d(1, -1, -1).asDiagonal();  // half turn about x
  else C.R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  // Snap round-off so that canonical axes give exact 0 / +-1 entries.
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double& v = C.R(r, c);
      if (std::abs(v) < 1e-15) v = 0;
      else if (std::abs(std::abs(v) - 1) < 1e-15) v = v > 0 ? 1 : -1;
    }
  preZ = pre * C;
  postZ = C.inverse() * post;
  postZIsIdentity = postZ.R.isIdentity(0) && postZ.p.isZero(0);
}

void RobotModel::compile() {
  chain.joints.assign(joints.size(), CompiledJoint{});
  math::Transform prevPost = base;  // frame the next fixed transform starts from
  for (std::size_t i = 0; i < joints.size(); ++i) {
    Joint& j = joints[i];
    j.prepare();
    CompiledJoint& c = chain.joints[i];
    c.fixed = prevPost * j.preZ;
    c.fixedIsTranslation = c.fixed.R.isIdentity(0);
    c.fixedIsRotation = c.fixed.p.isZero(0);
    const Eigen::Matrix3d& F = c.fixed.R;
    c.fixedIsXRotation = std::abs(F(0, 0) - 1) < 1e-15 && std::abs(F(0, 1)) < 1e-15 && std::abs(F(0, 2)) < 1e-15 &&
                         std::abs(F(1, 0)) < 1e-15 && std::abs(F(2, 0)) < 1e-15;
    c.cosAlpha = F(1, 1);
    c.sinAlpha = F(2, 1);
    c.revolute = j.revolute();
    c.offset = j.offset;
    c.post = j.postZ;
    c.postIsIdentity = j.postZIsIdentity;
    const LinkInertia& L = links.size() > i + 1 ? links[i + 1] : LinkInertia{};
    c.mass = L.mass;
    c.com = j.postZ * L.com;
    c.inertia = j.postZ.R * L.inertia * j.postZ.R.transpose();
    c.firstMoment = c.mass * c.com;
    c.inertiaOrigin = c.inertia + c.mass * (c.com.squaredNorm() * Eigen::Matrix3d::Identity() - c.com * c.com.transpose());
    prevPost = j.postZ;
  }
  chain.tool = prevPost * tool;
  chain.toolIsTranslation = chain.tool.R.isIdentity(0);
}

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
