#include "engine/MoveTo.hpp"

#include <cmath>
#include <stdexcept>

namespace wb::engine {

MoveTo::MoveTo(const model::RobotModel& m, const Eigen::VectorXd& target, double speedScale)
    : target_(target), from_(target), vmax_(m.dof()), amax_(m.dof()), scale_(speedScale) {
  if (target.size() != m.dof())
    throw std::invalid_argument("move: " + std::to_string(target.size()) + " joint values, the robot has " +
                                std::to_string(m.dof()));
  const int bad = m.firstJointOutsideLimits(target);
  if (bad >= 0)
    throw std::invalid_argument("move: the target of joint " + m.joints[static_cast<std::size_t>(bad)].name +
                                " is outside its limits");
  if (!(speedScale > 0 && speedScale <= 1)) throw std::invalid_argument("move: speed scale must be in (0, 1]");
  for (int i = 0; i < m.dof(); ++i) {
    const auto& l = m.joints[static_cast<std::size_t>(i)].limits;
    vmax_[i] = l.velocity > 0 ? l.velocity : 1.0;
    amax_[i] = l.acceleration > 0 ? l.acceleration : 10.0;
  }
}

void MoveTo::start(const ControlInput& in) noexcept {
  from_ = *in.lastCommand;
  t0_ = in.t;
  // Quintic rest-to-rest: peak velocity 1.875 d/T, peak acceleration 5.7735 d/T^2.
  T_ = 0.1;
  for (int i = 0; i < from_.size(); ++i) {
    const double d = std::abs(target_[i] - from_[i]);
    T_ = std::max({T_, 1.875 * d / (scale_ * vmax_[i]), std::sqrt(5.7735 * d / (scale_ * amax_[i]))});
  }
}

ControlStatus MoveTo::step(const ControlInput& in, Eigen::VectorXd& qRef, Eigen::VectorXd& qCmd) noexcept {
  const double tau = std::min(1.0, std::max(0.0, (in.t - t0_) / T_));
  const double s = tau * tau * tau * (10 + tau * (-15 + 6 * tau));
  qRef = from_ + s * (target_ - from_);
  qCmd = qRef;
  return tau >= 1.0 ? ControlStatus::Finished : ControlStatus::Running;
}

}  // namespace wb::engine
