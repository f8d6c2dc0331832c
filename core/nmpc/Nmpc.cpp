// SPDX-License-Identifier: Apache-2.0
#include "nmpc/Nmpc.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wb::nmpc {

const char* solverName(Solver s) {
  switch (s) {
    case Solver::Powell: return "powell";
    case Solver::LevenbergMarquardt: return "lm";
    case Solver::Ddp: return "ddp";
  }
  return "?";
}

const char* controllerName(Solver s) {
  switch (s) {
    case Solver::Powell: return "nmpc-powell";
    case Solver::LevenbergMarquardt: return "nmpc-lm";
    case Solver::Ddp: return "nmpc-ddp";
  }
  return "nmpc";
}

bool parseSolver(const std::string& name, Solver& out) {
  if (name == "powell") out = Solver::Powell;
  else if (name == "lm") out = Solver::LevenbergMarquardt;
  else if (name == "ddp") out = Solver::Ddp;
  else return false;
  return true;
}

namespace {
const model::RobotModel& checked(const std::shared_ptr<const model::RobotModel>& m,
                                 const std::shared_ptr<const trajectory::JointTrajectory>& ref, const NmpcOptions& o) {
  if (!m) throw std::invalid_argument("NMPC: no robot model");
  if (!ref) throw std::invalid_argument("NMPC: no reference trajectory");
  if (ref->dof() != m->dof())
    throw std::invalid_argument("NMPC: the reference has " + std::to_string(ref->dof()) + " joints, the robot " +
                                std::to_string(m->dof()));
  if (!(o.budget >= 0)) throw std::invalid_argument("NMPC: the time budget must be >= 0 s");
  if (!(o.lookahead >= 0)) throw std::invalid_argument("NMPC: the look-ahead must be >= 0 s");
  return *m;
}
}  // namespace

ArmMpcOptions armMpcOptions(const NmpcOptions& o) {
  if (!(o.mpcStep > 0) || o.mpcSteps < 1) throw std::invalid_argument("MPC: want at least 1 step of more than 0 s");
  ArmMpcOptions a;
  a.control = o.plant == PlantModel::Servo ? ArmControl::ServoTarget : ArmControl::Torque;
  a.steps = o.mpcSteps;
  a.step = o.mpcStep;
  if (o.horizon.steps() > 0) {  // the preset's length, a decision at least every mpcStep
    const int per = std::max(1, static_cast<int>(std::ceil(o.horizon.step / o.mpcStep - 1e-9)));
    a.steps = o.horizon.steps() * per;
    a.step = o.horizon.step / per;
  }
  a.weights = o.mpcWeights;
  a.obstacles = o.weights;
  a.linkRadius = o.linkRadius;
  a.pdBandwidth = o.pdBandwidth;
  a.sphereCapacity = o.sphereCapacity;
  a.dynamics = o.mpcDynamics;
  return a;
}

Nmpc::Nmpc(std::shared_ptr<const model::RobotModel> m, std::shared_ptr<const trajectory::JointTrajectory> ref,
           std::vector<JointBox> boxes, std::vector<Sphere> spheres, NmpcOptions opt)
    : m_(std::move(m)), ref_(std::move(ref)), opt_(opt),
      cost_(checked(m_, ref_, opt), opt.plant, opt.horizon, std::move(boxes), std::move(spheres), opt.weights, opt.linkRadius,
            opt.pdBandwidth, opt.sphereCapacity),
      powell_(m_->dof(), opt.powell), lm_(m_->dof(), cost_.residualCount(), opt.lm), previous_(Eigen::VectorXd::Zero(m_->dof())) {
  expired_ = [this] { return opt_.budget > 0 && std::chrono::steady_clock::now() > deadline_; };
  if (opt_.solver == Solver::Ddp) {
    std::vector<Sphere> spheres;
    for (int i = 0; i < cost_.sphereCount(); ++i) spheres.push_back(cost_.sphere(i));
    mpc_ = std::make_unique<ArmMpc>(*m_, armMpcOptions(opt_), cost_.boxes(), std::move(spheres), opt_.ddp);
  }
}

int Nmpc::setSpheres(const Sphere* spheres, int count) noexcept {
  if (mpc_) mpc_->problem().setSpheres(spheres, count);
  return cost_.setSpheres(spheres, count);
}

const NmpcStep& Nmpc::solve(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& p) noexcept {
  const auto t0 = std::chrono::steady_clock::now();
  deadline_ = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(opt_.budget));
  if (!mpc_) cost_.setProblem(*ref_, t, opt_.lookahead, q, qd);  // the MPC has its own
  PowellResult r;
  if (mpc_) {
    const DdpResult& d = mpc_->solve(*ref_, t, q, qd, p, expired_);
    r.evaluations = d.rollouts;
    r.iterations = d.iterations;
    r.stoppedByDeadline = d.stoppedByDeadline;
    r.value = d.cost;
  } else if (opt_.solver == Solver::Powell) {
    p = q;  // the thesis starts Powell at the measured joints
    r = powell_.minimize(cost_, p, expired_);
  } else {
    p = warm_ ? previous_ : q;
    r = lm_.minimize(cost_, p, expired_);
  }
  // Never command what the solver could not make sense of (the MPC falls back on its own).
  if (!mpc_ && !p.allFinite()) p = q;
  previous_ = p;
  warm_ = true;
  last_.evaluations = r.evaluations;
  last_.iterations = r.iterations;
  last_.stoppedByDeadline = r.stoppedByDeadline;
  last_.cost = r.value;
  last_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return last_;
}

}  // namespace wb::nmpc
