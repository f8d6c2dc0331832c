// SPDX-License-Identifier: Apache-2.0
#pragma once
// Always-on safety between the controller and the link. Whatever the controller asks for
// (NaN and inf included), the command that leaves has: position inside the soft limits
// (which lie inside the hard ones; an arm that starts between the two may only move back in), a step per cycle within velocity x period, a change of
// step within acceleration x period^2 unless braking for a limit demands more, and it slows
// down in time to stop before a soft limit.
#include <Eigen/Core>
#include <cstdint>

#include "model/RobotModel.hpp"

namespace wb::engine {

struct SafetyLimits {
  Eigen::VectorXd hardMin, hardMax;  ///< the robot file's joint ranges
  Eigen::VectorXd softMin, softMax;  ///< hard limits pulled in by the margin
  Eigen::VectorXd velocity;          ///< rad/s or m/s
  Eigen::VectorXd acceleration;      ///< rad/s^2 or m/s^2
  double followingError = 0.5;       ///< largest |q_measured - q_commanded| before a stop (rad or m)

  /// From the robot file. margin: fraction of each joint's range kept free at both ends.
  /// Joints without a velocity (acceleration) limit get `defaultVelocity` (`defaultAcceleration`).
  static SafetyLimits fromModel(const model::RobotModel& m, double margin = 0.01, double defaultVelocity = 1.0,
                                double defaultAcceleration = 10.0);
};

class SafetyFilter {
 public:
  /// Share of each velocity limit kept free (room for the transport's float rounding).
  static constexpr double kVelocityMargin = 1e-4;
  SafetyFilter(SafetyLimits limits, double period);
  const SafetyLimits& limits() const { return lim_; }
  double period() const { return dt_; }

  /// Start from a known command (the arm's position, at rest).
  void reset(const Eigen::VectorXd& q) noexcept;
  /// Filter `desired` into `command`; returns SampleFlag bits saying what was clamped.
  std::uint16_t apply(const Eigen::VectorXd& desired, Eigen::VectorXd& command) noexcept;
  /// Hold the last command exactly (E-stop and stops: no motion is commanded from now on).
  void hold(Eigen::VectorXd& command) noexcept;
  const Eigen::VectorXd& lastCommand() const { return last_; }
  /// False when the feedback moved further than the arm physically can since the last good
  /// feedback `cycles` periods ago (twice the speed limit, plus 0.01): a corrupted packet.
  bool plausibleFeedback(const Eigen::VectorXd& q, const Eigen::VectorXd& lastGood, int cycles) const noexcept;
  /// Index of the first measured joint outside the hard limits (with tolerance), or -1.
  int feedbackOutsideLimits(const Eigen::VectorXd& q, double tol = 0.01) const noexcept;

 private:
  SafetyLimits lim_;
  double dt_;
  Eigen::VectorXd last_, lastStep_;
};

}  // namespace wb::engine
