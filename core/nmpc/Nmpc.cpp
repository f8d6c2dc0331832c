// SPDX-License-Identifier: Apache-2.0
#include "nmpc/Nmpc.hpp"

#include <stdexcept>

namespace wb::nmpc {

const char* solverName(Solver s) { return s == Solver::Powell ? "powell" : "lm"; }

bool parseSolver(const std::string& name, Solver& out) {
  if (name == "powell") out = Solver::Powell;
  else if (name == "lm") out = Solver::LevenbergMarquardt;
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

Nmpc::Nmpc(std::shared_ptr<const model::RobotModel> m, std::shared_ptr<const trajectory::JointTrajectory> ref,
           std::vector<JointBox> boxes, std::vector<Sphere> spheres, NmpcOptions opt)
    : m_(std::move(m)), ref_(std::move(ref)), opt_(opt),
      cost_(checked(m_, ref_, opt), opt.plant, opt.horizon, std::move(boxes), std::move(spheres), opt.weights, opt.linkRadius,
            opt.pdBandwidth, opt.sphereCapacity),
      powell_(m_->dof(), opt.powell), lm_(m_->dof(), cost_.residualCount(), opt.lm), previous_(Eigen::VectorXd::Zero(m_->dof())) {
  expired_ = [this] { return opt_.budget > 0 && std::chrono::steady_clock::now() > deadline_; };
}

const NmpcStep& Nmpc::solve(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& p) noexcept {
  const auto t0 = std::chrono::steady_clock::now();
  deadline_ = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(opt_.budget));
  cost_.setProblem(*ref_, t, opt_.lookahead, q, qd);
  PowellResult r;
  if (opt_.solver == Solver::Powell) {
    p = q;  // the thesis starts Powell at the measured joints
    r = powell_.minimize(cost_, p, expired_);
  } else {
    p = warm_ ? previous_ : q;
    r = lm_.minimize(cost_, p, expired_);
  }
  if (!p.allFinite()) p = q;  // never command what the solver could not make sense of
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
