// SPDX-License-Identifier: Apache-2.0
#pragma once
// The prediction horizon of the NMPC: its length, the integration step and the integrator.
// The thesis compares 20 ms in 5 ms steps with 90 ms in 30 ms steps (ch. 7).
#include <string>

#include "sim/Integrator.hpp"

namespace wb::nmpc {

struct Horizon {
  double length = 0.02;  ///< s; 0: no prediction (appendix D's penalty on the target alone)
  double step = 0.005;   ///< s per integration step
  sim::Method method = sim::Method::Ode4;

  /// Integration steps over the horizon (0 without prediction).
  int steps() const;
  /// Empty if usable, otherwise what is wrong (negative, a step that does not divide the length...).
  std::string problem() const;

  static Horizon none() { return {0.0, 0.005, sim::Method::Ode4}; }
  static Horizon short20ms() { return {0.02, 0.005, sim::Method::Ode4}; }
  static Horizon long90ms() { return {0.09, 0.03, sim::Method::Ode4}; }
  /// 20 steps of 5 ms: the full-horizon MPC's own (its default without a preset).
  static Horizon mpc100ms() { return {0.1, 0.005, sim::Method::Ode4}; }
  /// "none", "20ms", "90ms" or "100ms"; false if unknown.
  [[nodiscard]] static bool parsePreset(const std::string& name, Horizon& out);
};

}  // namespace wb::nmpc
