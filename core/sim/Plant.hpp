// SPDX-License-Identifier: Apache-2.0
#pragma once
// A simulated robot: the dynamics stepped by a fixed-step integrator.
#include <Eigen/Core>
#include <memory>
#include <stdexcept>

#include "dynamics/Actuation.hpp"
#include "dynamics/DynamicsWorkspace.hpp"
#include "sim/Integrator.hpp"

namespace wb::sim {

enum class PlantKind {
  Rigid,    ///< input: joint torques; rigid links (friction optional)
  Motors,   ///< input: joint-side motor torques; reflected rotor inertia and motor damping added
  Voltage,  ///< input: motor voltages (DC motors, inductance neglected)
  Elastic,  ///< input: motor torques (link side); motor and link coupled by ks, bs per joint
};

struct PlantOptions {
  PlantKind kind = PlantKind::Rigid;
  Method method = Method::Ode4;
  int substeps = 1;  ///< integrator steps per step() call
  bool friction = false;
  double smoothVelocity = 1e-3;  ///< Coulomb friction as tanh(qd / this), rad/s
};

class Plant {
 public:
  /// Throws std::invalid_argument for an option the model cannot support (e.g. voltage
  /// without motor data, elastic without stiffness), naming the joint.
  Plant(const model::RobotModel& m, const PlantOptions& opt);

  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  /// Overwrite one joint's position and rate, keeping the time (an axis driven from outside).
  void setJoint(int i, double q, double qd) noexcept {
    x_[i] = q;
    x_[n_ + i] = qd;
  }
  /// Hold input u for dt seconds. No allocation.
  void step(const Eigen::Ref<const Eigen::VectorXd>& u, double dt) noexcept;

  double time() const { return t_; }
  int dof() const { return n_; }
  auto q() const { return x_.head(n_); }
  auto qd() const { return x_.segment(n_, n_); }
  /// Elastic: motor angles and rates (link side); otherwise equal to q and qd.
  auto motorAngle() const { return x_.segment(kind() == PlantKind::Elastic ? 2 * n_ : 0, n_); }
  auto motorRate() const { return x_.segment(kind() == PlantKind::Elastic ? 3 * n_ : n_, n_); }
  const Eigen::VectorXd& state() const { return x_; }
  PlantKind kind() const { return opt_.kind; }
  long derivativeEvaluations() const { return evaluations_; }
  /// False once a step met a singular inertia matrix or a non-finite state (the state stays finite).
  bool healthy() const { return healthy_; }

  /// dx/dt for input u (the state-space form x' = f(x, u)).
  void derivative(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                  Eigen::Ref<Eigen::VectorXd> dx) noexcept;

 private:
  const model::RobotModel& m_;
  PlantOptions opt_;
  int n_;
  dynamics::DynamicsOptions dyn_;
  dynamics::DynamicsWorkspace ws_;
  Integrator integrator_;
  Eigen::VectorXd x_, xBackup_, tau_, qdd_, coupling_, motorInertia_, motorDamping_, ks_, bs_;
  double t_ = 0;
  long evaluations_ = 0;
  bool healthy_ = true;
};

}  // namespace wb::sim
