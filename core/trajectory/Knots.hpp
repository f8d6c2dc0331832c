// SPDX-License-Identifier: Apache-2.0
#pragma once
// Knots on a Cartesian path: times, and the joint configurations inverse kinematics gives there.
#include <stdexcept>
#include <string>
#include <vector>

#include "math/Transform.hpp"
#include "model/RobotModel.hpp"
#include "trajectory/CartesianPath.hpp"
#include "util/Error.hpp"

namespace wb::trajectory {

enum class KnotPlacement {
  Time,       ///< uniform in time
  Curvature,  ///< uniform in the turning angle, the integral of curvature along the path
};
const char* placementName(KnotPlacement p);
[[nodiscard]] bool parsePlacement(const std::string& s, KnotPlacement& out);

/// A path the robot cannot follow (a knot out of reach): names the knot, its time and position.
struct TrajectoryError : Error {
  using Error::Error;
};

struct Knots {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> x;
  std::vector<Eigen::VectorXd> q, qd, qdd;  ///< joint values; rates from qd = J^+ xdot, qdd = J^+ (xddot - Jdot qd)
  std::vector<std::string> warnings;
};

/// Knot times in [0, T], first and last included (count >= 2).
std::vector<double> knotTimes(const CartesianPath& path, int count, KnotPlacement placement,
                              std::vector<std::string>* warnings = nullptr);

/// IK at every knot with the tool orientation `R`; each knot takes the solution nearest the
/// previous knot's (the first, the one nearest `seed`). Throws TrajectoryError naming the
/// first unreachable knot.
Knots solveKnots(const model::RobotModel& m, const CartesianPath& path, const Eigen::Matrix3d& R, int count,
                 KnotPlacement placement, const Eigen::VectorXd& seed);

}  // namespace wb::trajectory
