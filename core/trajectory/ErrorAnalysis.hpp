// SPDX-License-Identifier: Apache-2.0
#pragma once
// Dense sampling of an approximation: FK against the reference path, and the robot's limits.
#include <string>
#include <vector>

#include "trajectory/JointTrajectory.hpp"

namespace wb::trajectory {

struct LimitViolation {
  int joint = 0;  ///< index
  std::string jointName;
  std::string kind;  ///< "velocity" or "acceleration"
  double time = 0;   ///< first sample where it happens [s]
  double value = 0;  ///< largest |value| over the run
  double limit = 0;
};

struct Sampled {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q, qd, qdd;
  std::vector<Eigen::Vector3d> x, xRef;
  std::vector<double> error;  ///< |x - x_ref| [m]
  double maxError = 0, rmsError = 0, timeOfMax = 0;
  std::vector<LimitViolation> violations;  ///< one per joint and kind that exceeds its limit
};

/// `samples` >= 2 evenly spaced times over the trajectory, first and last included.
Sampled sampleAndCompare(const model::RobotModel& m, const CartesianPath& path, const JointTrajectory& traj, int samples);

}  // namespace wb::trajectory
