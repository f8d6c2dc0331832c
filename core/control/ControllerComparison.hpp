// SPDX-License-Identifier: Apache-2.0
#pragma once
// The `controllers` experiment: every tracking controller (adaptive included, from the file's parameters) on the same reference (a joint
// sweep from the ready pose and back) on the same plant (motors and friction on when the
// robot file has motor data), gains from one closed-loop bandwidth; a table of errors and
// torque effort. Deterministic (virtual time).
#include <memory>
#include <string>
#include <vector>

#include "control/TorqueController.hpp"
#include "control/TrackingSimulation.hpp"
#include "model/RobotModel.hpp"

namespace wb::control {

struct ComparisonOptions {
  double bandwidth = 25;  ///< wn of the closed loops [rad/s]
  double dt = 1e-3;       ///< control period [s]
  double settle = 1.0;    ///< s after the reference ends
  double speed = 0.5;     ///< share of the joint limits the sweep uses
};

struct ComparisonEntry {
  std::string name;
  TrackingResult result;
};

struct Comparison {
  std::string plant;  ///< "rigid" or "motors+friction"
  Eigen::VectorXd start, target;
  double duration = 0;
  std::vector<ComparisonEntry> entries;
};

/// Every joint has motor data (then the plants run with motors and friction).
bool hasMotors(const model::RobotModel& m);
/// The sweep's goal: from `start`, every joint a third of the way to the nearer end of its range.
Eigen::VectorXd sweepTarget(const model::RobotModel& m, const Eigen::VectorXd& start);
/// The sweep every controller study tracks: a joint move from `start` to sweepTarget at
/// `speed` (a share of the joint limits).
std::shared_ptr<const trajectory::JointTrajectory> sweepReference(const model::RobotModel& m, const Eigen::VectorXd& start,
                                                                  double speed);

/// Every controller with gains for `m` at its ready pose (throws GainError if a gain check fails).
std::vector<std::unique_ptr<TorqueController>> makeControllers(const model::RobotModel& m, const Eigen::VectorXd& q0,
                                                               double bandwidth, bool modelMotors);
Comparison compareControllers(const model::RobotModel& m, const ComparisonOptions& opt = {});

}  // namespace wb::control
