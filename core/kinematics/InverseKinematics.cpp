// SPDX-License-Identifier: Apache-2.0
#include "kinematics/InverseKinematics.hpp"

#include <cmath>
#include <cstdio>

#include "kinematics/DlsIk.hpp"
#include "kinematics/SphericalWristIk.hpp"

namespace wb::kinematics {

std::string missText(double positionError, double orientationError) {
  char b[64];
  std::snprintf(b, sizeof b, "%.1f mm and %.1f\u00b0", positionError * 1e3, orientationError * 180 / M_PI);
  return b;
}

IkResult solveIk(const model::RobotModel& m, const math::Transform& target, const Eigen::VectorXd& seed, bool flange) {
  if (auto analytic = SphericalWristIk::create(m)) {
    IkResult r = analytic->solve(target, seed, flange);
    if (r.reachable) return r;
    IkResult closest = solveDls(m, target, seed, flange);
    r.residual = closest.residual;
    r.solutions = {};
    if (closest.reachable) {  // only possible through round-off at a boundary: trust the numeric answer
      closest.message = "analytic solver found none; numeric solution used";
      return closest;
    }
    // Position and orientation apart, each in its unit (the residual mixes m and rad).
    if (!closest.solutions.empty())
      r.message += "; the closest reachable pose misses it by " +
                   missText(closest.solutions.front().positionError, closest.solutions.front().orientationError);
    r.solutions = closest.solutions;  // the best effort, flagged by reachable = false
    return r;
  }
  return solveDls(m, target, seed, flange);
}

}  // namespace wb::kinematics
