// SPDX-License-Identifier: Apache-2.0
#pragma once
// The NMPC's model of the arm: from the measured state, hold the decision p (a joint target,
// rad) for the horizon and integrate where the joints go. Two plants:
//   Servo   - the maker's controller takes p as its target; each axis answers as its servo,
//             q'' = wn^2 (p - q) - 2 zeta wn q' (the robot file's `servo`), as on the RV-2F.
//   PdPlus  - a torque-driven arm under an inner PD+ loop, tau = Kp (p - q) - Kd q' + g(q)
//             integrated through the rigid-body forward dynamics (two-link, Stanford).
// Either way the decision keeps its unit (rad), so appendix D's line-search interval holds.
// Preallocated; predict() does not allocate.
#include <Eigen/Core>
#include <vector>

#include "dynamics/Actuation.hpp"
#include "dynamics/DynamicsWorkspace.hpp"
#include "model/RobotModel.hpp"
#include "nmpc/Horizon.hpp"
#include "sim/Integrator.hpp"

namespace wb::nmpc {

enum class PlantModel { Servo, PdPlus };

class Predictor {
 public:
  /// PdPlus gains: kp = wn^2 m_ii, kd = 2 wn m_ii at the ready pose (critically damped) with
  /// wn = pdBandwidth. Throws std::invalid_argument for a horizon with a problem() or a
  /// bandwidth <= 0.
  Predictor(const model::RobotModel& m, PlantModel plant, const Horizon& h, double pdBandwidth = 10.0,
            dynamics::DynamicsOptions dyn = {});

  int steps() const { return steps_; }
  double stepLength() const { return h_.step; }
  PlantModel plant() const { return plant_; }
  const Eigen::VectorXd& kp() const { return kp_; }
  const Eigen::VectorXd& kd() const { return kd_; }

  /// Predicted q at t + k h, k = 1..steps(), for target p held from state (q0, qd0).
  /// Returns false if the model failed (non-finite state, singular inertia).
  bool predict(const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0, const Eigen::VectorXd& p) noexcept;
  const Eigen::VectorXd& predicted(int k) const { return q_[static_cast<std::size_t>(k - 1)]; }
  /// Predicted joint velocity at the horizon's end.
  auto finalVelocity() const { return x_.tail(n_); }

  /// The plant's input for target p at state (q, qd): the PD+ torque, or p itself for Servo.
  void input(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& p, Eigen::VectorXd& u) noexcept;

 private:
  const model::RobotModel& m_;
  PlantModel plant_;
  Horizon h_;
  int n_, steps_;
  dynamics::DynamicsOptions dyn_;
  dynamics::DynamicsWorkspace ws_;
  sim::Integrator integ_;
  Eigen::VectorXd wn_, zeta_, kp_, kd_, x_, tau_, g_, qdd_;
  const Eigen::VectorXd* target_ = nullptr;
  bool ok_ = true;
  std::vector<Eigen::VectorXd> q_;
};

}  // namespace wb::nmpc
