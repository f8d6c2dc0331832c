// SPDX-License-Identifier: Apache-2.0
#pragma once
// The thesis's integrator comparison (fig. 7.3): the same free motion integrated with each
// method at a coarse step, compared with Dormand-Prince at a fine step.
#include <vector>

#include "model/RobotModel.hpp"
#include "sim/Integrator.hpp"

namespace wb::sim {

struct IntegratorRun {
  Method method;
  double maxError = 0;   ///< max over joints and samples of |q - q_ref| [rad or m]
  double rmsError = 0;   ///< RMS over joints and samples
  long evaluations = 0;  ///< dynamics evaluations (the cost a machine cannot blur)
  double seconds = 0;    ///< wall time of the run (informative only)
};

struct IntegratorComparison {
  double horizon = 4.0, step = 0.01, referenceStep = 0.001;
  std::vector<IntegratorRun> runs;  ///< euler, ode3, ode4, ode5
};

/// Scenario: from the home configuration with joint velocities alternating +-0.5 (rad/s or
/// m/s), the motors hold the torque that balances gravity at the start, tau = g(q0); rigid
/// links, no friction. Throws std::invalid_argument for a non-positive horizon or step, or a
/// step that does not divide the horizon into a whole number of reference steps.
IntegratorComparison compareIntegrators(const model::RobotModel& m, double horizon = 4.0, double step = 0.01,
                                        double referenceStep = 0.001);

}  // namespace wb::sim
