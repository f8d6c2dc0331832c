// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the hot loops read: the chain rewritten so that every joint turns about (or slides
// along) the z axis of its own "motion frame", with one fixed transform between consecutive
// motion frames and the link inertias moved into the motion frames. Built by
// RobotModel::compile() from the joints as written in the file.
#include <Eigen/Core>
#include <vector>

#include "math/Transform.hpp"

namespace wb::model {

struct CompiledJoint {
  math::Transform fixed;  ///< previous motion frame (the world for joint 0) -> this joint's frame at zero motion
  bool fixedIsTranslation = false;
  bool fixedIsRotation = false;  ///< fixed.p is zero
  /// fixed.R is a rotation about x by alpha (true of DH links and of axis-offset chains with
  /// x/y/z axes): composing with it touches two columns only.
  bool fixedIsXRotation = false;
  double cosAlpha = 1, sinAlpha = 0;
  bool revolute = true;
  double offset = 0;
  math::Transform post;  ///< motion frame -> the link frame of the file
  bool postIsIdentity = true;
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();            ///< in the motion frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();        ///< about the COM, motion-frame axes
  Eigen::Vector3d firstMoment = Eigen::Vector3d::Zero();    ///< mass * com
  Eigen::Matrix3d inertiaOrigin = Eigen::Matrix3d::Zero();  ///< about the motion frame's origin
};

struct CompiledChain {
  std::vector<CompiledJoint> joints;
  math::Transform tool;  ///< last motion frame -> tool (world -> tool when there are no joints)
  bool toolIsTranslation = true;
};

}  // namespace wb::model
