// SPDX-License-Identifier: Apache-2.0
#include "trajectory/Study.hpp"

#include <stdexcept>

namespace wb::trajectory {

StudyResult runStudy(const model::RobotModel& m, const StudyRequest& r, const Eigen::VectorXd& seed) {
  if (r.knots < 2) throw std::invalid_argument("need at least 2 knots (got " + std::to_string(r.knots) + ")");
  if (r.samples < 2) throw std::invalid_argument("need at least 2 samples (got " + std::to_string(r.samples) + ")");
  StudyResult out;
  out.path = makePath(r.path);
  out.knots = solveKnots(m, *out.path, m.presetOrientation, r.knots, r.placement, seed);
  out.warnings = out.knots.warnings;
  for (Method meth : r.methods) {
    std::shared_ptr<const JointTrajectory> traj = approximate(meth, out.knots);
    for (int k : traj->kinks())
      out.warnings.push_back(std::string(methodName(meth)) + ": only C0 at knot " + std::to_string(k + 1));
    out.entries.push_back({meth, traj, sampleAndCompare(m, *out.path, *traj, r.samples)});
  }
  return out;
}

}  // namespace wb::trajectory
