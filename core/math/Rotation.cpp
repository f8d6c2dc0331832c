// SPDX-License-Identifier: Apache-2.0
#include "math/Rotation.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace wb::math {

Eigen::Matrix3d rotX(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}
Eigen::Matrix3d rotY(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}
Eigen::Matrix3d rotZ(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Matrix3d axisAngle(const Eigen::Vector3d& k, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  const Eigen::Matrix3d K = skew(k);
  return Eigen::Matrix3d::Identity() + s * K + (1.0 - c) * K * K;
}

Eigen::Matrix3d rpyToRotation(const Eigen::Vector3d& rpy) { return rotZ(rpy.z()) * rotY(rpy.y()) * rotX(rpy.x()); }

Eigen::Vector3d rotationToRpy(const Eigen::Matrix3d& R) {
  const double sp = -R(2, 0);
  if (std::abs(sp) >= 1.0 - 1e-12) {
    // Gimbal lock: only roll - yaw (or roll + yaw) is defined; report it all as yaw.
    const double pitch = std::copysign(M_PI / 2, sp);
    const double yaw = std::atan2(-R(0, 1), R(1, 1));
    return {0.0, pitch, yaw};
  }
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(sp), std::atan2(R(1, 0), R(0, 0))};
}

Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

Eigen::Matrix3d rpyRateToOmega(const Eigen::Vector3d& rpy) {
  // omega = z * yaw' + Rz(yaw) y * pitch' + Rz(yaw) Ry(pitch) x * roll'
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  Eigen::Matrix3d E;
  E << cy * cp, -sy, 0, sy * cp, cy, 0, -sp, 0, 1;
  return E;
}

double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a <= 0) a += 2 * M_PI;
  return a - M_PI;
}

}  // namespace wb::math
