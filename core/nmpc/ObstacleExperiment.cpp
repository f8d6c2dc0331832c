#include "nmpc/ObstacleExperiment.hpp"

#include <cmath>

#include "engine/Engine.hpp"
#include "link/SimulatedLink.hpp"
#include "model/RobotLoader.hpp"
#include "trajectory/Knots.hpp"

namespace wb::nmpc {

namespace {
constexpr double kJ1 = M_PI / 2, kJ2 = M_PI / 15, kDuration = 1.5;
}

std::vector<JointBox> thesisObstacles(const Eigen::VectorXd& start) {
  std::vector<JointBox> boxes;
  for (double j1 : {0.5, 1.1}) {
    JointBox b;
    b.centre = start;
    b.centre[0] = start[0] + j1;
    b.centre[1] = start[1] + kJ2 * (j1 / kJ1);  // on the straight joint-space path
    b.halfSize = Eigen::VectorXd::Constant(start.size(), 3.0);
    b.halfSize[0] = 0.12;
    b.halfSize[1] = 0.12;
    boxes.push_back(b);
  }
  return boxes;
}

ObstacleExperimentResult runObstacleExperiment(const ThesisNmpcOptions& opt, double period) {
  auto m = std::make_shared<const model::RobotModel>(model::loadRobot("rv2f"));
  Eigen::VectorXd start = m->readyPose();  // (0, 0, 90, 0, 90, 0) deg: joints 1 and 2 at 0 as in the thesis
  Eigen::VectorXd goal = start;
  goal[0] += kJ1;
  goal[1] += kJ2;
  trajectory::Knots k;
  k.t = {0.0, kDuration};
  k.q = {start, goal};
  k.qd = k.qdd = {Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6)};
  std::shared_ptr<const trajectory::JointTrajectory> ref = trajectory::approximate(trajectory::Method::Ptp5, k);

  ObstacleExperimentResult r;
  r.obstacles = thesisObstacles(start);
  engine::EngineConfig cfg;
  cfg.virtualTime = true;
  cfg.followingError = 1.0;  // the detour is intended
  engine::Engine e(m, std::make_unique<link::SimulatedLink>(*m, period, start), cfg);
  std::string err;
  if (!e.open(err)) throw std::runtime_error(err);
  auto nmpc = std::make_shared<ThesisNmpc>(ref, r.obstacles, opt);
  e.post(engine::EngineCommand::run(nmpc));
  r.minDistance.assign(r.obstacles.size(), 1e9);
  const auto cycles = static_cast<std::uint64_t>((kDuration + opt.settle + 1.0) / period);
  for (std::uint64_t c = 0; c < cycles; ++c) {
    e.runCycles(1);
    r.evaluationsMax = std::max(r.evaluationsMax, nmpc->lastResult().evaluations);
    engine::CycleSample s;
    while (e.samples().tryPop(s)) r.samples.push_back(s);
    if (e.summary().tasksFinished > 0 || e.summary().stop != engine::StopReason::None) break;
  }
  for (const auto& s : r.samples) {
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(s.q.data(), 6);
    const Eigen::VectorXd qr = Eigen::Map<const Eigen::VectorXd>(s.qRef.data(), 6);
    for (std::size_t b = 0; b < r.obstacles.size(); ++b) r.minDistance[b] = std::min(r.minDistance[b], r.obstacles[b].distance(q));
    r.maxTrackingError = std::max(r.maxTrackingError, (qr - q).cwiseAbs().maxCoeff());
    r.maxDeviation = std::max(r.maxDeviation, std::abs(q[1] - qr[1]));
  }
  if (!r.samples.empty()) {
    const auto& s = r.samples.back();
    r.finalError = 0;
    for (int i = 0; i < 6; ++i) r.finalError = std::max(r.finalError, std::abs(goal[i] - s.q[static_cast<std::size_t>(i)]));
  }
  r.stopped = e.summary().stop != engine::StopReason::None;
  return r;
}

}  // namespace wb::nmpc
