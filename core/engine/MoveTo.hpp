// SPDX-License-Identifier: Apache-2.0
#pragma once
// A rest-to-rest quintic move from wherever the command is when it starts to a fixed joint
// target, timed from the joint limits (speedScale of velocity and acceleration). Built on
// the GUI side with its target; start() and step() only do arithmetic on preallocated
// vectors, so jog steps, Home and slider moves need no trajectory object.
#include "engine/MotionGenerator.hpp"
#include "model/RobotModel.hpp"

namespace wb::engine {

class MoveTo final : public MotionGenerator {
 public:
  /// Throws std::invalid_argument when the target has the wrong size or lies outside the limits.
  /// The model must outlive the controller.
  MoveTo(const model::RobotModel& m, const Eigen::VectorXd& target, double speedScale = 0.3);
  const char* name() const noexcept override { return "move"; }
  void start(const MotionInput& in) noexcept override;
  MotionStatus step(const MotionInput& in, Eigen::VectorXd& qRef, Eigen::VectorXd& qCmd) noexcept override;
  double duration() const { return T_; }

 private:
  const model::RobotModel& m_;
  Eigen::VectorXd target_, from_;
  double scale_, t0_ = 0, T_ = 0;
};

}  // namespace wb::engine
