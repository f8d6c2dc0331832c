// SPDX-License-Identifier: Apache-2.0
#pragma once
// Joint-space moves the engine runs: a rest-to-rest quintic from one configuration to
// another, timed from the joint limits, and joint waypoint files (wb-joint-path/1).
#include <memory>
#include <string>

#include "model/RobotModel.hpp"
#include "trajectory/JointTrajectory.hpp"

namespace wb::trajectory {

/// Shortest duration of a ptp5 move a -> b that keeps every joint within speedScale of its
/// velocity and acceleration limits (peak velocity 1.875 d/T, peak acceleration 5.7735 d/T^2),
/// at least minDuration.
double moveDuration(const model::RobotModel& m, const Eigen::VectorXd& a, const Eigen::VectorXd& b, double speedScale = 0.5,
                    double minDuration = 0.2);
/// A ptp5 move a -> b starting at time 0. Throws TrajectoryError if b is outside the limits.
std::unique_ptr<JointTrajectory> jointMove(const model::RobotModel& m, const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                           double speedScale = 0.5);

/// A joint waypoint file:
///   {"format": "wb-joint-path/1", "angle_unit": "rad" | "deg", "method": "ptp5" | "spline3" | ...,
///    "points": [{"t": 0, "q": [...]}, ...]}
/// Throws TrajectoryError "<file>: <field>: <reason>" (wrong joint count, times not
/// increasing, a point outside the limits, unknown method).
std::unique_ptr<JointTrajectory> loadJointPath(const std::string& path, const model::RobotModel& m);
[[nodiscard]] std::unique_ptr<JointTrajectory> parseJointPath(const std::string& text, const std::string& origin,
                                                              const model::RobotModel& m);

}  // namespace wb::trajectory
