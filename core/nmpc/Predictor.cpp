// SPDX-License-Identifier: Apache-2.0
#include "nmpc/Predictor.hpp"

#include <stdexcept>

#include "dynamics/ForwardDynamics.hpp"
#include "dynamics/MassMatrix.hpp"
#include "dynamics/NewtonEuler.hpp"

namespace wb::nmpc {

Predictor::Predictor(const model::RobotModel& m, PlantModel plant, const Horizon& h, double pdBandwidth,
                     dynamics::DynamicsOptions dyn)
    : m_(m), plant_(plant), h_(h), n_(m.dof()), steps_(h.steps()), dyn_(dyn), ws_(m), integ_(h.method, 2 * m.dof()) {
  if (const std::string p = h.problem(); !p.empty()) throw std::invalid_argument("NMPC: " + p);
  if (!(pdBandwidth > 0)) throw std::invalid_argument("NMPC: the PD+ bandwidth must be > 0 rad/s");
  wn_.resize(n_);
  zeta_.resize(n_);
  for (int i = 0; i < n_; ++i) {
    const model::Servo s = m.joints[static_cast<std::size_t>(i)].servoOrDefault();
    wn_[i] = s.naturalFrequency;
    zeta_[i] = s.damping;
  }
  Eigen::MatrixXd M(n_, n_);
  dynamics::massMatrix(m, m.readyPose(), ws_, M);
  if (dyn.motors) dynamics::addReflectedInertia(m, M);
  kp_ = (pdBandwidth * pdBandwidth) * M.diagonal();
  kd_ = (2 * pdBandwidth) * M.diagonal();
  x_.resize(2 * n_);
  tau_ = g_ = qdd_ = Eigen::VectorXd::Zero(n_);
  q_.assign(static_cast<std::size_t>(steps_), Eigen::VectorXd::Zero(n_));
}

void Predictor::input(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& p,
                      Eigen::VectorXd& u) noexcept {
  if (plant_ == PlantModel::Servo) {
    u = p;
    return;
  }
  dynamics::gravityTorque(m_, q, ws_, g_);
  u = kp_.cwiseProduct(p - q) - kd_.cwiseProduct(qd) + g_;
}

bool Predictor::predict(const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0, const Eigen::VectorXd& p) noexcept {
  x_.head(n_) = q0;
  x_.tail(n_) = qd0;
  target_ = &p;
  ok_ = true;
  auto f = [this](double, const auto& x, auto& dx) {
    const auto q = x.head(n_);
    const auto qd = x.tail(n_);
    dx.head(n_) = qd;
    if (plant_ == PlantModel::Servo) {
      dx.tail(n_) = wn_.cwiseProduct(wn_).cwiseProduct(*target_ - q) - 2 * zeta_.cwiseProduct(wn_).cwiseProduct(qd);
      return;
    }
    dynamics::gravityTorque(m_, q, ws_, g_);
    tau_ = kp_.cwiseProduct(*target_ - q) - kd_.cwiseProduct(qd) + g_;
    if (!dynamics::forwardDynamics(m_, q, qd, tau_, dyn_, ws_, qdd_)) {
      ok_ = false;
      qdd_.setZero();
    }
    dx.tail(n_) = qdd_;
  };
  for (int k = 0; k < steps_; ++k) {
    integ_.step(f, k * h_.step, h_.step, x_);
    q_[static_cast<std::size_t>(k)] = x_.head(n_);
  }
  return ok_ && x_.allFinite();
}

}  // namespace wb::nmpc
