// SPDX-License-Identifier: Apache-2.0
#pragma once
// A torque controller against the simulated plant in virtual time: reference from a joint
// trajectory, zero-order hold of the torque for each step, deterministic.
#include <atomic>
#include <vector>

#include "control/TorqueController.hpp"
#include "model/RobotModel.hpp"
#include "sim/Plant.hpp"
#include "trajectory/JointTrajectory.hpp"

namespace wb::control {

struct TrackingOptions {
  double dt = 1e-3;         ///< control period [s]
  sim::PlantOptions plant;  ///< the simulated robot (rigid, motors, friction...)
  int recordEvery = 1;      ///< keep every k-th sample
  /// Optional, for a run on a worker thread: set to stop early; progress in [0, 1] written back.
  const std::atomic<bool>* cancel = nullptr;
  std::atomic<double>* progress = nullptr;
};

struct TrackingResult {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q, qRef, tau;
  double maxError = 0;     ///< max over time of max |q_ref - q| over joints [rad]
  double rmsError = 0;     ///< RMS over time and joints [rad]
  double finalError = 0;   ///< max |q_ref - q| at the end [rad]; NaN after a divergence (there is no end)
  double rmsTorque = 0;    ///< RMS torque over time and joints [N m]
  bool healthy = true;     ///< the plant stayed finite and well-posed
  bool cancelled = false;  ///< stopped by TrackingOptions::cancel
  /// The loop blew up: the state or the torque went non-finite or beyond kDivergedError /
  /// kDivergedVelocity (no stable arm gets there). The run stops at divergedAt [s].
  bool diverged = false;
  double divergedAt = 0;
};

/// A tracking error [rad or m] and a joint speed [rad/s or m/s] that only an unstable loop reaches.
inline constexpr double kDivergedError = 100.0;
inline constexpr double kDivergedVelocity = 1e4;

/// Run `duration` seconds; the plant starts at q0 (default: the reference's start), at rest.
TrackingResult simulateTracking(const model::RobotModel& m, TorqueController& c, const trajectory::JointTrajectory& ref,
                                double duration, const TrackingOptions& opt, const Eigen::VectorXd* q0 = nullptr);

}  // namespace wb::control
