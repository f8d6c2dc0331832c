// SPDX-License-Identifier: Apache-2.0
#pragma once
#include "kinematics/IkResult.hpp"
#include "math/Transform.hpp"
#include "model/RobotModel.hpp"

namespace wb::kinematics {

struct DlsOptions {
  int maxIterations = 300;
  double tolerance = 1e-12;  ///< stop when position [m] and orientation [rad] errors are below
  double lambda0 = 1e-2;     ///< initial damping (Levenberg-Marquardt: adapted each step)
  int restarts = 8;          ///< extra seeded random starts when the first does not converge
  unsigned randomSeed = 12345;
};

/// Numeric inverse kinematics for any chain: damped least squares on the 6-D pose error with
/// adaptive damping, each step projected onto the joint limits. For fewer than 6 joints the
/// closest reachable pose is found and its residual reported.
IkResult solveDls(const model::RobotModel& m, const math::Transform& target, const Eigen::VectorXd& seed, bool flange = false,
                  const DlsOptions& opt = {});

}  // namespace wb::kinematics
