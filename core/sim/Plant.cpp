// SPDX-License-Identifier: Apache-2.0
#include "sim/Plant.hpp"

#include "dynamics/ForwardDynamics.hpp"
#include "dynamics/NewtonEuler.hpp"

namespace wb::sim {
namespace {

int stateSize(const model::RobotModel& m, PlantKind k) { return (k == PlantKind::Elastic ? 4 : 2) * m.dof(); }

}  // namespace

Plant::Plant(const model::RobotModel& m, const PlantOptions& opt)
    : m_(m), opt_(opt), n_(m.dof()), ws_(m), integrator_(opt.method, stateSize(m, opt.kind)),
      x_(Eigen::VectorXd::Zero(stateSize(m, opt.kind))), xBackup_(x_), tau_(n_), qdd_(n_), coupling_(n_),
      motorInertia_(Eigen::VectorXd::Zero(n_)), motorDamping_(Eigen::VectorXd::Zero(n_)), ks_(Eigen::VectorXd::Zero(n_)),
      bs_(Eigen::VectorXd::Zero(n_)) {
  if (opt.substeps < 1) throw std::invalid_argument("plant: substeps must be >= 1");
  dyn_.friction = opt.friction;
  dyn_.smoothVelocity = opt.smoothVelocity;
  dyn_.motors = opt.kind == PlantKind::Motors || opt.kind == PlantKind::Voltage;
  for (int i = 0; i < n_; ++i) {
    const auto& j = m.joints[i];
    if (opt.kind == PlantKind::Rigid) continue;
    if (!j.motor) throw std::invalid_argument("plant: joint " + j.name + " has no motor data");
    const model::Motor& mo = *j.motor;
    if (opt.kind == PlantKind::Voltage && (mo.resistance <= 0 || mo.torqueConstant <= 0))
      throw std::invalid_argument("plant: joint " + j.name + " needs torque_constant and resistance for voltage input");
    if (opt.kind == PlantKind::Elastic) {
      if (mo.stiffness <= 0) throw std::invalid_argument("plant: joint " + j.name + " has no transmission stiffness");
      if (mo.rotorInertia <= 0) throw std::invalid_argument("plant: joint " + j.name + " has no rotor inertia");
      motorInertia_[i] = mo.gearRatio * mo.gearRatio * mo.rotorInertia;
      motorDamping_[i] = mo.gearRatio * mo.gearRatio * mo.damping;
      ks_[i] = mo.stiffness;
      bs_[i] = mo.transmissionDamping;
    }
  }
}

void Plant::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  x_.setZero();
  x_.head(n_) = q;
  x_.segment(n_, n_) = qd;
  if (opt_.kind == PlantKind::Elastic) {
    // Start with the springs at rest under gravity: theta = q + g(q) / ks.
    dynamics::gravityTorque(m_, q, ws_, tau_);
    x_.segment(2 * n_, n_) = q + tau_.cwiseQuotient(ks_);
    x_.segment(3 * n_, n_) = qd;
  }
  t_ = 0;
  healthy_ = true;
}

void Plant::derivative(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
                       Eigen::Ref<Eigen::VectorXd> dx) noexcept {
  ++evaluations_;
  const auto q = x.head(n_), qd = x.segment(n_, n_);
  dx.head(n_) = qd;
  switch (opt_.kind) {
    case PlantKind::Rigid:
    case PlantKind::Motors: tau_ = u; break;
    case PlantKind::Voltage: dynamics::motorTorqueFromVoltage(m_, qd, u, tau_); break;
    case PlantKind::Elastic: {
      const auto th = x.segment(2 * n_, n_), thd = x.segment(3 * n_, n_);
      coupling_ = ks_.cwiseProduct(th - q) + bs_.cwiseProduct(thd - qd);
      tau_ = coupling_;
      dx.segment(2 * n_, n_) = thd;
      dx.segment(3 * n_, n_) = (u - coupling_ - motorDamping_.cwiseProduct(thd)).cwiseQuotient(motorInertia_);
      break;
    }
  }
  if (!dynamics::forwardDynamics(m_, q, qd, tau_, dyn_, ws_, qdd_)) {
    healthy_ = false;
    qdd_.setZero();
  }
  dx.segment(n_, n_) = qdd_;
}

void Plant::step(const Eigen::Ref<const Eigen::VectorXd>& u, double dt) noexcept {
  const double h = dt / opt_.substeps;
  xBackup_ = x_;
  auto f = [this, &u](double, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> dx) {
    derivative(x, u, dx);
  };
  for (int s = 0; s < opt_.substeps; ++s) integrator_.step(f, t_ + s * h, h, x_);
  if (!x_.allFinite()) {
    x_ = xBackup_;  // keep the last good state rather than spreading NaN
    healthy_ = false;
  }
  t_ += dt;
}

}  // namespace wb::sim
