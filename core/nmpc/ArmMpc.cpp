// SPDX-License-Identifier: Apache-2.0
#include "nmpc/ArmMpc.hpp"

#include <algorithm>

namespace wb::nmpc {

ArmMpc::ArmMpc(const model::RobotModel& m, const ArmMpcOptions& opt, std::vector<JointBox> boxes, std::vector<Sphere> spheres,
               DdpSettings s)
    : n_(m.dof()), problem_(m, opt, std::move(boxes), std::move(spheres)), ddp_(2 * m.dof(), m.dof(), opt.steps, s),
      x0_(2 * m.dof()), blend_(m.dof()) {
  ddp_.prepare(problem_);
}

const DdpResult& ArmMpc::solve(const trajectory::JointTrajectory& ref, double t, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qd, Eigen::VectorXd& u, const std::function<bool()>& expired) noexcept {
  problem_.setReference(ref, t);
  const int N = ddp_.steps();
  if (warm_) {
    const double s = (t - tPrev_) / problem_.options().step;
    ddp_.shiftBy(s);
    // What entered at the end has no plan yet: the reference's own input, in the share of
    // the last step that is new (a cycle shorter than a step keeps most of the old plan).
    if (s > 0) {
      const double f = std::min(1.0, s);
      blend_ = (1 - f) * ddp_.control(N - 1) + f * problem_.referenceInput(N - 1);
      ddp_.setControl(N - 1, blend_);
    }
  } else {
    for (int k = 0; k < N; ++k) ddp_.setControl(k, problem_.referenceInput(k));
  }
  x0_.head(n_) = q;
  x0_.tail(n_) = qd;
  last_ = ddp_.solve(problem_, x0_, expired);
  u = ddp_.control(0);
  warm_ = u.allFinite();
  if (!warm_) u = problem_.referenceInput(0);
  tPrev_ = t;
  return last_;
}

}  // namespace wb::nmpc
