// SPDX-License-Identifier: Apache-2.0
#include "nmpc/Sphere.hpp"

#include <algorithm>
#include <limits>

#include "kinematics/ForwardKinematics.hpp"

namespace wb::nmpc {

ArmSegments::ArmSegments(const model::RobotModel& m, double linkRadius)
    : m_(m), ws_(m), linkRadius_(linkRadius), a_(static_cast<std::size_t>(m.dof() + 1)),
      b_(static_cast<std::size_t>(m.dof() + 1)) {
  update(m.readyPose());
}

void ArmSegments::update(const Eigen::VectorXd& q) noexcept {
  kinematics::forwardKinematics(m_, q, ws_, true);
  const std::size_t n = ws_.frames.size();
  for (std::size_t i = 0; i + 1 < n; ++i) {
    a_[i] = ws_.frames[i].p;
    b_[i] = ws_.frames[i + 1].p;
  }
  a_[n - 1] = ws_.frames[n - 1].p;  // flange to tool point
  b_[n - 1] = ws_.tool.p;
}

double ArmSegments::clearance(const Sphere& s, int i) const noexcept {
  const auto& a = a_[static_cast<std::size_t>(i)];
  const Eigen::Vector3d ab = b_[static_cast<std::size_t>(i)] - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 1e-18 ? std::clamp((s.centre - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (s.centre - (a + u * ab)).norm() - s.radius - linkRadius_;
}

void ArmSegments::clearanceGradient(const Sphere& s, int i, Eigen::Ref<Eigen::VectorXd> grad) const noexcept {
  const auto k = static_cast<std::size_t>(i);
  const Eigen::Vector3d& a = a_[k];
  const Eigen::Vector3d ab = b_[k] - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 1e-18 ? std::clamp((s.centre - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  const Eigen::Vector3d p = a + u * ab, d = s.centre - p;
  const double dist = d.norm();
  grad.setZero();
  if (!(dist > 1e-12)) return;
  const Eigen::Vector3d dir = d / dist;  // d clearance = -dir . dp (u's own change is second order)
  // a is on link i (moved by joints 0..i-1), b on link i+1 (joints 0..i); the last segment,
  // flange to tool point, lies on the last link.
  const int last = static_cast<int>(a_.size()) - 1;
  const int na = i, nb = i == last ? i : i + 1;
  for (int j = 0; j < nb; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    const Eigen::Vector3d& z = ws_.axisDir[jj];
    const bool rev = m_.chain.joints[jj].revolute;
    const Eigen::Vector3d va = j < na ? (rev ? Eigen::Vector3d(z.cross(a - ws_.axisPoint[jj])) : z) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d vb = rev ? Eigen::Vector3d(z.cross(b_[k] - ws_.axisPoint[jj])) : z;
    grad[j] = -dir.dot((1 - u) * va + u * vb);
  }
}

double ArmSegments::clearance(const Sphere& s) const noexcept {
  double d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count(); ++i) d = std::min(d, clearance(s, i));
  return d;
}

}  // namespace wb::nmpc
