// SPDX-License-Identifier: Apache-2.0
#pragma once
// One run of the controller explorer: any tracking controller, the NMPC (Powell or LM on a
// PD+ inner loop) or the full-horizon MPC (DDP on the torques), with Cartesian spheres, on a robot's joint sweep from its ready pose, on
// the simulated plant in virtual time (motors and friction on when the robot file has motor
// data). The GUI runs it on a worker thread; deterministic apart from the step times.
#include <atomic>
#include <string>
#include <vector>

#include "control/TrackingSimulation.hpp"
#include "nmpc/Nmpc.hpp"

namespace wb::study {

struct ControllerRunRequest {
  std::string robot = "puma560";  ///< a built-in name or a robot file
  std::string controller = "pd";  ///< one of controllerNames()
  double bandwidth = 25;          ///< rad/s, the closed loops of the tracking controllers
  nmpc::Horizon horizon = nmpc::Horizon::short20ms();
  std::vector<nmpc::Sphere> spheres;  ///< for the NMPC
  double speed = 0.5;                 ///< share of the joint limits the sweep uses
  double dt = 1e-3;                   ///< control period [s]
  double settle = 0.5;                ///< s after the sweep
  const std::atomic<bool>* cancel = nullptr;
  std::atomic<double>* progress = nullptr;
};

struct ControllerRun {
  std::string robot, controller, plant;
  control::TrackingResult result;
  std::vector<double> clearance;    ///< per recorded sample, the links' least clearance to any sphere [m]
  std::vector<double> stepSeconds;  ///< per recorded sample, the controller's step time [s]
  std::vector<double> cost;         ///< NMPC only: the cost of the applied decision
  double iterationsMean = 0;        ///< NMPC only: the solver's iterations per cycle
  int iterationsMax = 0;
  Eigen::VectorXd start, target;
};

/// The 9 tracking controllers of the comparison, then "nmpc-powell", "nmpc-lm" and the
/// full-horizon MPC "nmpc-ddp".
std::vector<std::string> controllerNames();
/// Throws std::invalid_argument (unknown robot or controller, bad option) or control::GainError.
ControllerRun runController(const ControllerRunRequest& req);

}  // namespace wb::study
