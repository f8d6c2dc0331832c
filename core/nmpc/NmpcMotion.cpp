// SPDX-License-Identifier: Apache-2.0
#include "nmpc/NmpcMotion.hpp"

#include <algorithm>

#include "kinematics/ForwardKinematics.hpp"

namespace wb::nmpc {

namespace {
NmpcOptions withRoom(const NmpcMotionOptions& o) {
  NmpcOptions n = o.nmpc;
  if (o.feed) n.sphereCapacity = std::max(n.sphereCapacity, world::ObstacleSet::kMax);
  return n;
}
}  // namespace

NmpcMotion::NmpcMotion(std::shared_ptr<const model::RobotModel> m, std::shared_ptr<const trajectory::JointTrajectory> ref,
                       std::vector<JointBox> boxes, std::vector<Sphere> spheres, const NmpcMotionOptions& opt)
    : opt_(opt), nmpc_(m, std::move(ref), std::move(boxes), std::move(spheres), withRoom(opt)), kin_(*m), m_(m) {
  qd_ = qdd_ = qPlan_ = Eigen::VectorXd::Zero(nmpc_.reference().dof());
}

void NmpcMotion::publishPlan() noexcept {
  const ArmMpc* mpc = nmpc_.mpc();
  if (!mpc || !opt_.plan) return;
  path_.count = std::min(mpc->steps() + 1, PlannedPath::kMax);
  for (int k = 0; k < path_.count; ++k) {
    qPlan_ = mpc->plannedJoints(k);
    if (!qPlan_.allFinite()) return;  // nothing to draw from a plan that failed
    kinematics::forwardKinematics(*m_, qPlan_, kin_, false);
    const Eigen::Vector3d& p = kin_.tool.p;
    path_.points[static_cast<std::size_t>(k)] = {p.x(), p.y(), p.z()};
  }
  opt_.plan->publish(path_);
}

const char* NmpcMotion::name() const noexcept { return controllerName(nmpc_.options().solver); }

void NmpcMotion::start(const engine::MotionInput& in) noexcept {
  t0_ = in.t;
  nmpc_.reset();
  if (opt_.nmpc.budget == 0 && opt_.budgetShare > 0) nmpc_.setBudget(opt_.budgetShare * in.dt);
}

engine::MotionStatus NmpcMotion::step(const engine::MotionInput& in, Eigen::VectorXd& qRef, Eigen::VectorXd& qCmd) noexcept {
  const auto& ref = nmpc_.reference();
  const double t = ref.startTime() + (in.t - t0_);
  ref.evaluate(t, qRef, qd_, qdd_);
  if (opt_.feed && opt_.feed->read(set_)) {
    const int n = std::min(set_.count, world::ObstacleSet::kMax);
    for (int i = 0; i < n; ++i) {
      const auto& s = set_.spheres[static_cast<std::size_t>(i)];
      fed_[static_cast<std::size_t>(i)] = {Eigen::Vector3d(s[0], s[1], s[2]), s[3]};
    }
    nmpc_.setSpheres(fed_.data(), n);
  }
  nmpc_.solve(t, *in.q, *in.qd, qCmd);
  publishPlan();
  const double after = t - ref.endTime();
  if (after < opt_.settle) return engine::MotionStatus::Running;
  const bool arrived = opt_.arrival <= 0 || (*in.q - qRef).cwiseAbs().maxCoeff() <= opt_.arrival;
  return arrived || after >= opt_.maxSettle ? engine::MotionStatus::Finished : engine::MotionStatus::Running;
}

}  // namespace wb::nmpc
