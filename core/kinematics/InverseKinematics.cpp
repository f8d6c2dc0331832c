#include "kinematics/InverseKinematics.hpp"

#include "kinematics/DlsIk.hpp"
#include "kinematics/SphericalWristIk.hpp"

namespace wb::kinematics {

IkResult solveIk(const model::RobotModel& m, const math::Transform& target, const Eigen::VectorXd& seed,
                 bool flange) {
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
    r.message += "; closest reachable pose has residual " + std::to_string(closest.residual);
    r.solutions = closest.solutions;  // the best effort, flagged by reachable = false
    return r;
  }
  return solveDls(m, target, seed, flange);
}

}  // namespace wb::kinematics
