#include "nmpc/ThesisNmpc.hpp"

#include <stdexcept>

namespace wb::nmpc {

ThesisNmpc::ThesisNmpc(std::shared_ptr<const trajectory::JointTrajectory> reference, std::vector<JointBox> obstacles,
                       ThesisNmpcOptions opt)
    : ref_(std::move(reference)), obstacles_(std::move(obstacles)), opt_(opt),
      powell_(ref_ ? ref_->dof() : 1, opt.powell) {
  if (!ref_) throw std::invalid_argument("NMPC: no reference trajectory");
  const int n = ref_->dof();
  for (const auto& o : obstacles_)
    if (o.centre.size() != n || o.halfSize.size() != n || (o.halfSize.array() < 0).any())
      throw std::invalid_argument("NMPC: every obstacle needs " + std::to_string(n) + " centre values and " +
                                  std::to_string(n) + " half-sizes >= 0 (rad)");
  start_ = end_ = x_ = qd_ = qdd_ = Eigen::VectorXd::Zero(n);
  cost_.start = &start_;
  cost_.end = &end_;
  cost_.obstacles = &obstacles_;
  cost_.weights = &opt_.weights;
  if (opt_.budget > 0) expired_ = [this] { return std::chrono::steady_clock::now() > deadline_; };
}

void ThesisNmpc::start(const engine::ControlInput& in) noexcept { t0_ = in.t; }

engine::ControlStatus ThesisNmpc::step(const engine::ControlInput& in, Eigen::VectorXd& qRef, Eigen::VectorXd& qCmd) noexcept {
  if (opt_.budget > 0)
    deadline_ = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                        std::chrono::duration<double>(opt_.budget));
  const double t = ref_->startTime() + (in.t - t0_);
  ref_->evaluate(t, qRef, qd_, qdd_);
  ref_->evaluate(t + opt_.lookahead, end_, qd_, qdd_);
  start_ = *in.q;
  x_ = *in.q;  // the thesis starts Powell at the measured joints
  last_ = powell_.minimize(cost_, x_, expired_);
  qCmd = x_;
  return t >= ref_->endTime() + opt_.settle ? engine::ControlStatus::Finished : engine::ControlStatus::Running;
}

}  // namespace wb::nmpc
