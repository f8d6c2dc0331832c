// SPDX-License-Identifier: Apache-2.0
#pragma once
// The thesis's horizon comparison (ch. 7, figs. 7.5-7.6): the NMPC on the two-link mechanism
// and on the Stanford arm, predicting over 20 ms in 5 ms steps and over 90 ms in 30 ms steps.
// Each arm makes a joint sweep from its ready pose (every joint a third of the way to the
// nearer end of its range) on the rigid plant, virtual time, the torque-level NMPC (PD+ inner
// loop) as the controller. Errors in joint space and at the tool.
#include <string>
#include <vector>

#include "control/TrackingSimulation.hpp"
#include "nmpc/Nmpc.hpp"
#include "nmpc/ObstacleExperiment.hpp"

namespace wb::nmpc {

struct HorizonRun {
  std::string robot, preset;  ///< "20ms" or "90ms"
  Horizon horizon;
  control::TrackingResult result;
  double maxToolError = 0;                                  ///< max |p_ref - p| of the tool point [m]
  double rmsToolError = 0;                                  ///< RMS over samples [m]
  Eigen::Vector3d meanToolError = Eigen::Vector3d::Zero();  ///< mean p_ref - p per axis [m]
  double earlyMaxError = 0;                                 ///< max joint error over the first fifth of the move [rad]
  int evaluationsMax = 0;
  util::Percentiles stepTimes;  ///< s
};

struct HorizonExperimentOptions {
  Solver solver = Solver::Powell;
  double dt = 1e-3;    ///< control period [s]
  double speed = 0.5;  ///< share of the joint limits the sweep uses
};

/// Both presets on "twolink" and "stanford" (or the robots named).
std::vector<HorizonRun> runHorizonExperiment(const HorizonExperimentOptions& opt = {},
                                             const std::vector<std::string>& robots = {"twolink", "stanford"});

}  // namespace wb::nmpc
