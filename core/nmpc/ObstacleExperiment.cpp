// SPDX-License-Identifier: Apache-2.0
#include "nmpc/ObstacleExperiment.hpp"

#include <algorithm>
#include <cmath>

#include "engine/Engine.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "link/SimulatedLink.hpp"
#include "model/RobotLoader.hpp"
#include "trajectory/Knots.hpp"

namespace wb::nmpc {

namespace {
constexpr double kJ1 = M_PI / 2, kJ2 = M_PI / 15, kDuration = 1.5;
constexpr double kPlaces[] = {0.5, 1.1};        // joint 1 offsets of the two boxes [rad]
constexpr double kSpherePlaces[] = {0.6, 1.0};  // and of the spheres (clear of the arm at both ends)

Eigen::VectorXd onPath(const Eigen::VectorXd& start, double j1) {
  Eigen::VectorXd q = start;
  q[0] = start[0] + j1;
  q[1] = start[1] + kJ2 * (j1 / kJ1);  // the straight joint-space path
  return q;
}
}  // namespace

std::vector<JointBox> thesisObstacles(const Eigen::VectorXd& start) {
  std::vector<JointBox> boxes;
  for (double j1 : kPlaces) {
    JointBox b;
    b.centre = onPath(start, j1);
    b.halfSize = Eigen::VectorXd::Constant(start.size(), 3.0);
    b.halfSize[0] = 0.12;
    b.halfSize[1] = 0.12;
    boxes.push_back(b);
  }
  return boxes;
}

std::vector<Sphere> thesisSpheres(const model::RobotModel& m, const Eigen::VectorXd& start) {
  std::vector<Sphere> spheres;
  for (double j1 : kSpherePlaces) spheres.push_back({kinematics::toolPose(m, onPath(start, j1)).p, 0.03});
  return spheres;
}

ObstacleExperimentResult runObstacleExperiment(const ObstacleExperimentOptions& opt) {
  auto m = std::make_shared<const model::RobotModel>(model::loadRobot("rv2f"));
  Eigen::VectorXd start = m->readyPose();  // (0, 0, 90, 0, 90, 0) deg: joints 1 and 2 at 0 as in the thesis
  const Eigen::VectorXd goal = onPath(start, kJ1);
  trajectory::Knots k;
  k.t = {0.0, kDuration};
  k.q = {start, goal};
  k.qd = k.qdd = {Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6)};
  std::shared_ptr<const trajectory::JointTrajectory> ref = trajectory::approximate(trajectory::Method::Ptp5, k);

  ObstacleExperimentResult r;
  r.options = opt;
  if (opt.obstacles == ObstacleKind::JointBoxes) r.boxes = thesisObstacles(start);
  else r.spheres = thesisSpheres(*m, start);
  engine::EngineConfig cfg;
  cfg.virtualTime = true;
  cfg.followingError = 1.0;  // the detour is intended
  engine::Engine e(m, std::make_unique<link::SimulatedLink>(*m, opt.period, start), cfg);
  std::string err;
  if (!e.open(err)) throw std::runtime_error(err);
  NmpcMotionOptions co;
  co.nmpc.solver = opt.solver;
  co.nmpc.horizon = opt.horizon;
  co.budgetShare = 0;  // virtual time: every step runs to the solver's own end (deterministic)
  co.nmpc.weights.boxTerm = opt.boxTerm;
  co.nmpc.mpcSteps = opt.mpcSteps;
  co.nmpc.mpcStep = opt.mpcStep;
  // The run ends once the arm is back at the goal (or 2 s after the reference ends): the final
  // error says whether it returns to the path, not how far it got in a fixed time.
  co.arrival = 2e-4;
  co.maxSettle = 2.0;
  auto nmpc = std::make_shared<NmpcMotion>(m, ref, r.boxes, r.spheres, co);
  e.post(engine::EngineCommand::run(nmpc));
  const auto cycles = static_cast<std::uint64_t>((kDuration + co.maxSettle + 0.5) / opt.period);
  for (std::uint64_t c = 0; c < cycles; ++c) {
    e.runCycles(1);
    const NmpcStep& s = nmpc->last();
    if (s.evaluations > 0) {  // the controller stepped this cycle
      r.stepSeconds.push_back(s.seconds);
      r.cost.push_back(s.cost);
      r.evaluationsMax = std::max(r.evaluationsMax, s.evaluations);
      r.deadlineStops += s.stoppedByDeadline ? 1 : 0;
    }
    engine::CycleSample sample;
    while (e.samples().tryPop(sample)) r.samples.push_back(sample);
    if (e.summary().motionsFinished > 0 || e.summary().stop != engine::StopReason::None) break;
  }
  const std::size_t nObstacles = r.boxes.size() + r.spheres.size();
  r.minDistance.assign(nObstacles, 1e9);
  r.minDistanceAt.assign(nObstacles, 0.0);
  auto least = [&](std::size_t b, double d, double t) {
    if (d < r.minDistance[b]) {
      r.minDistance[b] = d;
      r.minDistanceAt[b] = t;
    }
  };
  double sq = 0;
  for (const auto& s : r.samples) {
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(s.q.data(), 6);
    const Eigen::VectorXd qr = Eigen::Map<const Eigen::VectorXd>(s.qRef.data(), 6);
    const double t = s.t - r.samples.front().t;
    for (std::size_t b = 0; b < r.boxes.size(); ++b) least(b, r.boxes[b].distance(q), t);
    for (std::size_t b = 0; b < r.spheres.size(); ++b) least(b, nmpc->nmpc().cost().sphereClearance(q, b), t);
    r.maxTrackingError = std::max(r.maxTrackingError, (qr - q).cwiseAbs().maxCoeff());
    sq += (qr - q).squaredNorm();
    r.maxDeviation = std::max(r.maxDeviation, std::abs(q[1] - qr[1]));
  }
  if (!r.samples.empty()) {
    r.rmsTrackingError = std::sqrt(sq / (6.0 * static_cast<double>(r.samples.size())));
    const auto& s = r.samples.back();
    for (int i = 0; i < 6; ++i) r.finalError = std::max(r.finalError, std::abs(goal[i] - s.q[static_cast<std::size_t>(i)]));
    r.arrivalTime = s.t - r.samples.front().t;
  }
  r.stopped = e.summary().stop != engine::StopReason::None;
  r.stepTimes = util::percentiles(r.stepSeconds);
  return r;
}

}  // namespace wb::nmpc
