// SPDX-License-Identifier: Apache-2.0
#pragma once
// The dynamics' linearity in the inertial (and actuation) parameters, for any chain:
//   Y(q, qd, v, a) phi = M(q) a + C(q, qd) v + g(q)  [+ J a + Fv qd + Fc tanh(qd / eps)]
// phi per link (in its motion frame): m, m c (3), inertia about the frame origin
// (xx, xy, xz, yy, yz, zz); then per joint, when `actuation`: armature J = Rm^2 Am, viscous
// Fv (+ Rm^2 Bm), Coulomb Fc. Each column is the Newton-Euler dynamics of a one-parameter
// model; C(q, qd) v = (c(qd + v) - c(qd) - c(v)) / 2 because the Christoffel form is
// bilinear and symmetric in its two velocities.
#include <vector>

#include "dynamics/Actuation.hpp"
#include "dynamics/DynamicsWorkspace.hpp"
#include "model/RobotModel.hpp"

namespace wb::control {

class Regressor {
 public:
  static constexpr int kPerLink = 10;
  static constexpr int kPerJoint = 3;

  explicit Regressor(const model::RobotModel& m, bool actuation = false, double smoothVelocity = 1e-3);
  int parameters() const { return p_; }
  int dof() const { return n_; }
  /// Y (n x parameters()). No allocation.
  void compute(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& v, const Eigen::VectorXd& a,
               Eigen::MatrixXd& Y) noexcept;
  /// phi of a model (its motors and friction as `opt` says).
  Eigen::VectorXd parametersOf(const model::RobotModel& m, const dynamics::DynamicsOptions& opt = {}) const;

 private:
  int n_, p_;
  bool actuation_;
  double eps_;
  std::vector<model::RobotModel> basis_;  // one per rigid-body parameter
  dynamics::DynamicsWorkspace ws_;
  Eigen::VectorXd zero_, sum_, t0_, t1_, t2_, t3_, colMass_;
};

}  // namespace wb::control
