// SPDX-License-Identifier: Apache-2.0
#include "nmpc/LiveNmpc.hpp"

#include <stdexcept>

#include "control/ControllerComparison.hpp"

namespace wb::nmpc {

LiveNmpc makeLiveNmpc(std::shared_ptr<const model::RobotModel> m, const Eigen::VectorXd& q0, const LiveNmpcRequest& req) {
  if (q0.size() != m->dof())
    throw std::invalid_argument("live NMPC: the start pose has " + std::to_string(q0.size()) + " joints, the " + m->name + " " +
                                std::to_string(m->dof()));
  NmpcMotionOptions o;  // servo plant, budget 15 % of the period
  o.feed = req.feed;
  o.plan = req.plan;
  o.arrival = 2e-3;  // on a live arm the motion ends where the sweep ends, not behind it
  if (!parseSolver(req.solver, o.nmpc.solver))
    throw std::invalid_argument("unknown NMPC solver '" + req.solver + "' (powell, lm or ddp)");
  if (!Horizon::parsePreset(req.horizon, o.nmpc.horizon))
    throw std::invalid_argument("unknown horizon preset '" + req.horizon + "' (none, 20ms, 90ms or 100ms)");
  std::shared_ptr<const trajectory::JointTrajectory> ref = control::sweepReference(*m, q0, req.speed);
  LiveNmpc out;
  out.duration = ref->endTime() - ref->startTime();
  out.motion = std::make_shared<NmpcMotion>(std::move(m), std::move(ref), std::vector<JointBox>{}, req.spheres, o);
  return out;
}

}  // namespace wb::nmpc
