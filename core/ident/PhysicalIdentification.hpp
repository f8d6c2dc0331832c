// SPDX-License-Identifier: Apache-2.0
#pragma once
// Identification of the rigid-body model's physical parameters (beyond the thesis): the
// dynamics are linear in them, tau = Y(q, qd, qdd) phi (control::Regressor: per link m,
// m c, the inertia about the frame origin; per joint, with actuation, the armature, viscous
// and Coulomb friction). A multi-axis excitation (a Fourier series per joint, inside the
// limits) gives the stacked W phi = tau; only combinations of phi act on tau, so W's
// column-pivoting QR picks the base parameters (a basis of identifiable combinations,
// beta = phi_1 + K phi_2) and least squares estimates them. Compared with the robot file's
// values through the same combinations and by predicting the torques of another run.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "model/RobotModel.hpp"

namespace wb::ident {

struct PhysicalOptions {
  bool actuation = false;    ///< also armature and friction (needs motor data in the robot file)
  double duration = 20;      ///< s of excitation
  double dt = 0.01;          ///< s between samples
  int harmonics = 5;         ///< of the base frequency 0.1 Hz
  double amplitude = 0.6;    ///< of each joint's half range, at most
  double torqueNoise = 0.0;  ///< N m (std dev), added to the measured torques
  unsigned seed = 1;
};

struct PhysicalResult {
  int parameters = 0, baseParameters = 0, samples = 0;
  std::vector<std::string> baseNames;   ///< the pivot parameter each base combination is named after
  Eigen::VectorXd estimated, fromFile;  ///< base parameters: identified and the robot file's
  double conditionNumber = 0;           ///< of the base regressor (column-scaled)
  double validationTorqueRms = 0;       ///< N m, of the true torques on another run
  double validationErrorRms = 0;        ///< N m, predicted minus true there
  double largestRelativeError = 0;      ///< over the base parameters larger than 1 % of the largest
};

/// Throws std::invalid_argument (actuation without motor data, bad options).
PhysicalResult identifyPhysical(const model::RobotModel& m, const PhysicalOptions& o = {});

}  // namespace wb::ident
