// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <Eigen/Core>

namespace wb::model {

/// Mass properties of one rigid link, in the link's own frame.
struct LinkInertia {
  double mass = 0;                                    ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< m
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< kg m^2, about the COM
};

}  // namespace wb::model
