// SPDX-License-Identifier: Apache-2.0
#pragma once
// One path, its knots and every chosen approximation sampled and compared: what the
// trajectory panels show and the CLI prints.
#include <memory>
#include <vector>

#include "trajectory/ErrorAnalysis.hpp"
#include "trajectory/Preset.hpp"

namespace wb::trajectory {

struct StudyRequest {
  PathSpec path;
  int knots = 11;
  KnotPlacement placement = KnotPlacement::Time;
  std::vector<Method> methods = allMethods();
  int samples = 501;
};

struct StudyResult {
  std::shared_ptr<const CartesianPath> path;
  Knots knots;
  struct Entry {
    Method method;
    std::shared_ptr<const JointTrajectory> trajectory;
    Sampled sampled;
  };
  std::vector<Entry> entries;
  std::vector<std::string> warnings;
};

/// Throws std::invalid_argument (bad parameter) or TrajectoryError (unreachable knot).
StudyResult runStudy(const model::RobotModel& m, const StudyRequest& r, const Eigen::VectorXd& seed);

}  // namespace wb::trajectory
