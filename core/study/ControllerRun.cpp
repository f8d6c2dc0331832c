// SPDX-License-Identifier: Apache-2.0
#include "study/ControllerRun.hpp"

#include <stdexcept>

#include "control/ControllerComparison.hpp"
#include "model/RobotLoader.hpp"
#include "nmpc/NmpcTorque.hpp"
#include "nmpc/TimedTorque.hpp"

namespace wb::study {

std::vector<std::string> controllerNames() {
  return {"pd",
          "pid",
          "pd+gravity",
          "feedforward",
          "computed-torque-pd",
          "computed-torque-pid",
          "lqr",
          "adaptive-slotine-li",
          "pd+neural",
          "nmpc-powell",
          "nmpc-lm",
          "nmpc-ddp"};
}

ControllerRun runController(const ControllerRunRequest& req) {
  if (!(req.dt > 0) || !(req.speed > 0 && req.speed <= 1) || !(req.settle >= 0) || !(req.bandwidth > 0))
    throw std::invalid_argument("controller run: dt and bandwidth must be > 0, speed in (0, 1], settle >= 0");
  auto m = std::make_shared<const model::RobotModel>(model::loadRobot(req.robot));
  ControllerRun out;
  out.robot = m->name;
  out.controller = req.controller;
  const bool motors = control::hasMotors(*m);
  out.plant = motors ? "motors+friction" : "rigid";
  out.start = m->readyPose();
  out.target = control::sweepTarget(*m, out.start);
  std::shared_ptr<const trajectory::JointTrajectory> ref = control::sweepReference(*m, out.start, req.speed);
  const double duration = ref->endTime() - ref->startTime() + req.settle;

  std::unique_ptr<control::TorqueController> c;
  nmpc::Nmpc* optimiser = nullptr;  // the NMPC's, for its step times and cost
  nmpc::Solver solver{};
  if (req.controller.rfind("nmpc-", 0) == 0 && nmpc::parseSolver(req.controller.substr(5), solver)) {
    nmpc::NmpcOptions o;
    o.solver = solver;
    // The MPC's model of a motor-driven arm carries the rotors and a smooth friction.
    if (motors) o.mpcDynamics = {true, true, 0.05};
    o.horizon = req.horizon;
    o.lookahead = req.horizon.length;
    auto t = std::make_unique<nmpc::NmpcTorque>(m, ref, std::vector<nmpc::JointBox>{}, req.spheres, o);
    optimiser = &t->nmpc();
    c = std::move(t);
  } else {
    for (auto& candidate : control::makeControllers(*m, out.start, req.bandwidth, motors))
      if (req.controller == candidate->name()) c = std::move(candidate);
    if (!c) throw std::invalid_argument("controller run: unknown controller '" + req.controller + "'");
  }
  control::TrackingOptions t;
  t.dt = req.dt;
  t.plant.kind = motors ? sim::PlantKind::Motors : sim::PlantKind::Rigid;
  t.plant.friction = motors;
  t.plant.smoothVelocity = 1e-3;
  t.recordEvery = std::max(1, static_cast<int>(std::lround(5e-3 / req.dt)));  // a sample every ~5 ms
  t.cancel = req.cancel;
  t.progress = req.progress;
  nmpc::TimedTorque timed(*c, optimiser, t.recordEvery, static_cast<std::size_t>(duration / req.dt / t.recordEvery) + 2);
  out.result = control::simulateTracking(*m, timed, *ref, duration, t);
  out.stepSeconds = std::move(timed.seconds);
  out.cost = std::move(timed.cost);
  out.iterationsMax = timed.iterationsMax;
  out.iterationsMean = timed.steps > 0 ? static_cast<double>(timed.iterationsSum) / static_cast<double>(timed.steps) : 0.0;
  if (!req.spheres.empty()) {
    nmpc::ArmSegments arm(*m);
    out.clearance.reserve(out.result.q.size());
    for (const auto& q : out.result.q) {
      arm.update(q);
      double d = 1e9;
      for (const auto& s : req.spheres) d = std::min(d, arm.clearance(s));
      out.clearance.push_back(d);
    }
  }
  return out;
}

}  // namespace wb::study
