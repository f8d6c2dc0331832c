// SPDX-License-Identifier: Apache-2.0
#pragma once
// A rigid transform as rotation + translation. Lighter than Eigen::Isometry3d (no 4x4 storage,
// no homogeneous row) for the per-joint compositions of the kinematic hot loops.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace wb::math {

struct Transform {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();

  static Transform identity() { return {}; }
  static Transform translation(const Eigen::Vector3d& t) {
    Transform x;
    x.p = t;
    return x;
  }
  static Transform rotation(const Eigen::Matrix3d& r) {
    Transform x;
    x.R = r;
    return x;
  }

  Transform operator*(const Transform& b) const {
    Transform c;
    c.R.noalias() = R * b.R;
    c.p.noalias() = R * b.p;
    c.p += p;
    return c;
  }
  Eigen::Vector3d operator*(const Eigen::Vector3d& v) const { return R * v + p; }
  Transform inverse() const {
    Transform x;
    x.R = R.transpose();
    x.p.noalias() = -(x.R * p);
    return x;
  }
  Eigen::Matrix4d matrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = R;
    m.topRightCorner<3, 1>() = p;
    return m;
  }
};

}  // namespace wb::math
