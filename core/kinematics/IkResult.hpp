// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

namespace wb::kinematics {

struct IkSolution {
  Eigen::VectorXd q;
  std::string shoulder;         ///< analytic: "front" / "back" (wrist ahead of / behind joint 1's axis)
  std::string elbow;            ///< analytic: "up" / "down" (elbow above / below the shoulder-wrist line)
  std::string wrist;            ///< analytic: "noflip" / "flip" (sign of sin q5)
  double positionError = 0;     ///< m
  double orientationError = 0;  ///< rad
};

struct IkResult {
  std::string method;                     ///< "analytic" or "dls"
  std::vector<IkSolution> solutions;      ///< inside the joint limits, nearest the seed first
  std::vector<IkSolution> outsideLimits;  ///< exact solutions the joint limits exclude
  double residual = 0;                    ///< best max(position [m], orientation [rad]) error
  bool reachable = false;
  std::string message;  ///< why not, or notes (singular, limits)
};

/// "12.3 mm and 4.5°": how far a pose is missed, for messages a person reads.
std::string missText(double positionError, double orientationError);

}  // namespace wb::kinematics
