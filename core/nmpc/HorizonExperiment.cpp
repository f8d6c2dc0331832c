// SPDX-License-Identifier: Apache-2.0
#include "nmpc/HorizonExperiment.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "control/ControllerComparison.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "model/RobotLoader.hpp"
#include "nmpc/NmpcTorque.hpp"
#include "nmpc/TimedTorque.hpp"
#include "trajectory/JointMove.hpp"

namespace wb::nmpc {

std::vector<HorizonRun> runHorizonExperiment(const HorizonExperimentOptions& opt, const std::vector<std::string>& robots) {
  std::vector<HorizonRun> out;
  for (const auto& name : robots) {
    auto m = std::make_shared<const model::RobotModel>(model::loadRobot(name));
    const Eigen::VectorXd start = m->readyPose();
    std::shared_ptr<const trajectory::JointTrajectory> ref = control::sweepReference(*m, start, opt.speed);
    const double duration = ref->endTime() - ref->startTime() + 0.5;
    for (const char* preset : {"20ms", "90ms"}) {
      HorizonRun run;
      run.robot = m->name;
      run.preset = preset;
      if (!Horizon::parsePreset(preset, run.horizon)) throw std::logic_error(std::string("horizon preset ") + preset);
      NmpcOptions o;
      o.solver = opt.solver;
      o.horizon = run.horizon;
      o.lookahead = run.horizon.length;  // appendix D's end point at the horizon's end
      NmpcTorque nmpc(m, ref, {}, {}, o);
      TimedTorque timed(nmpc, &nmpc.nmpc(), 1, static_cast<std::size_t>(duration / opt.dt) + 2);
      control::TrackingOptions t;
      t.dt = opt.dt;
      run.result = control::simulateTracking(*m, timed, *ref, duration, t);
      run.evaluationsMax = timed.evaluationsMax;
      run.stepTimes = util::percentiles(timed.seconds);
      const double early = 0.2 * (ref->endTime() - ref->startTime());  // r.t counts from the start
      double sq = 0;
      const auto& r = run.result;
      for (std::size_t k = 0; k < r.t.size(); ++k) {
        const Eigen::Vector3d e = kinematics::toolPose(*m, r.qRef[k]).p - kinematics::toolPose(*m, r.q[k]).p;
        run.maxToolError = std::max(run.maxToolError, e.norm());
        run.meanToolError += e;
        sq += e.squaredNorm();
        if (r.t[k] <= early) run.earlyMaxError = std::max(run.earlyMaxError, (r.qRef[k] - r.q[k]).cwiseAbs().maxCoeff());
      }
      if (!r.t.empty()) {
        run.meanToolError /= static_cast<double>(r.t.size());
        run.rmsToolError = std::sqrt(sq / static_cast<double>(r.t.size()));
      }
      out.push_back(std::move(run));
    }
  }
  return out;
}

}  // namespace wb::nmpc
