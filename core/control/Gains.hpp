// SPDX-License-Identifier: Apache-2.0
#pragma once
// Joint-space gains and their stability conditions. Every check throws GainError with a
// sentence naming the joint, the gain and the condition.
#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include "util/Error.hpp"

namespace wb::control {

/// Gains the loop cannot run with (which gain, of which joint, and why).
struct GainError : Error {
  using Error::Error;
};

struct JointGains {
  Eigen::VectorXd kp;  ///< N m/rad (per unit inertia after linearisation: 1/s^2)
  Eigen::VectorXd kd;  ///< N m s/rad (1/s)
  Eigen::VectorXd ki;  ///< N m/(rad s) (1/s^3); empty or zero: no integral action

  /// The same gains on every one of n joints.
  static JointGains uniform(int n, double kp, double kd, double ki = 0);
  /// kp = wn^2 m, kd = 2 zeta wn m per joint (m: effective inertia; 1 after linearisation).
  static JointGains fromBandwidth(const Eigen::VectorXd& inertia, double wn, double zeta);
  bool integral() const { return ki.size() > 0 && (ki.array() != 0).any(); }
};

/// Sizes match n, every gain finite and kp > 0, kd > 0, ki >= 0; and with integral action the
/// Routh-Hurwitz condition of m s^3 + kd s^2 + kp s + ki (m: each joint's effective inertia,
/// ones after feedback linearisation): kd kp > m ki. `what` names the controller.
void checkGains(const JointGains& g, int n, const Eigen::VectorXd& inertia, const std::string& what);

}  // namespace wb::control
