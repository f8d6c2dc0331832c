// SPDX-License-Identifier: Apache-2.0
#pragma once
// Follows a joint trajectory in time: q_cmd = q_ref(t - t_start). Refuses to start (Fault)
// when the trajectory does not begin where the arm is commanded, so it can never jump.
#include <memory>

#include "engine/MotionGenerator.hpp"
#include "trajectory/JointTrajectory.hpp"

namespace wb::engine {

class FollowTrajectory final : public MotionGenerator {
 public:
  /// startTolerance: largest allowed |q_traj(start) - last command| per joint (rad or m).
  explicit FollowTrajectory(std::shared_ptr<const trajectory::JointTrajectory> traj, double startTolerance = 0.02);
  const char* name() const noexcept override { return "trajectory"; }
  void start(const MotionInput& in) noexcept override;
  MotionStatus step(const MotionInput& in, Eigen::VectorXd& qRef, Eigen::VectorXd& qCmd) noexcept override;
  const trajectory::JointTrajectory& trajectory() const { return *traj_; }

 private:
  std::shared_ptr<const trajectory::JointTrajectory> traj_;
  double tolerance_;
  double t0_ = 0;
  bool badStart_ = false;
  Eigen::VectorXd qd_, qdd_;
};

}  // namespace wb::engine
