// SPDX-License-Identifier: Apache-2.0
#include "control/Regressor.hpp"

#include <cmath>

#include "dynamics/NewtonEuler.hpp"

namespace wb::control {

namespace {
void setLink(model::CompiledJoint& j, double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& inertiaAtCom) {
  j.mass = mass;
  j.com = com;
  j.inertia = inertiaAtCom;
  j.firstMoment = mass * com;
  j.inertiaOrigin = inertiaAtCom + mass * (com.squaredNorm() * Eigen::Matrix3d::Identity() - com * com.transpose());
}
}  // namespace

Regressor::Regressor(const model::RobotModel& m, bool actuation, double smoothVelocity)
    : n_(m.dof()), p_(Regressor::kPerLink * m.dof() + (actuation ? Regressor::kPerJoint * m.dof() : 0)), actuation_(actuation),
      eps_(smoothVelocity), ws_(m) {
  model::RobotModel blank = m;
  for (auto& j : blank.chain.joints) setLink(j, 0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero());
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  static const int pairs[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
  for (int k = 0; k < n_; ++k) {
    for (int p = 0; p < kPerLink; ++p) {
      model::RobotModel b = blank;
      auto& j = b.chain.joints[static_cast<std::size_t>(k)];
      if (p == 0) {
        setLink(j, 1, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero());
      } else if (p <= 3) {
        // m = 1, m c = e, inertia about the origin 0: the column of m is subtracted later.
        const Eigen::Vector3d e = I3.col(p - 1);
        setLink(j, 1, e, -(I3 - e * e.transpose()));
      } else {
        Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
        const auto& ab = pairs[p - 4];
        E(ab[0], ab[1]) = E(ab[1], ab[0]) = 1;
        setLink(j, 0, Eigen::Vector3d::Zero(), E);
      }
      basis_.push_back(std::move(b));
    }
  }
  zero_ = Eigen::VectorXd::Zero(n_);
  sum_ = t0_ = t1_ = t2_ = t3_ = colMass_ = zero_;
}

void Regressor::compute(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& v, const Eigen::VectorXd& a,
                        Eigen::MatrixXd& Y) noexcept {
  sum_ = qd + v;
  for (int k = 0; k < n_; ++k) {
    for (int p = 0; p < kPerLink; ++p) {
      const model::RobotModel& b = basis_[static_cast<std::size_t>(k * kPerLink + p)];
      dynamics::inverseDynamics(b, q, zero_, a, ws_, t0_);  // M a + g
      dynamics::coriolisVector(b, q, sum_, ws_, t1_);
      dynamics::coriolisVector(b, q, qd, ws_, t2_);
      dynamics::coriolisVector(b, q, v, ws_, t3_);
      auto col = Y.col(k * kPerLink + p);
      col = t0_ + 0.5 * (t1_ - t2_ - t3_);
      if (p == 0) colMass_ = col;
      else if (p <= 3) col -= colMass_;
    }
  }
  if (!actuation_) return;
  Y.rightCols(kPerJoint * n_).setZero();
  for (int i = 0; i < n_; ++i) {
    const int c = kPerLink * n_ + kPerJoint * i;
    Y(i, c) = a[i];
    Y(i, c + 1) = qd[i];
    Y(i, c + 2) = eps_ > 0 ? std::tanh(qd[i] / eps_) : static_cast<double>((qd[i] > 0) - (qd[i] < 0));
  }
}

Eigen::VectorXd Regressor::parametersOf(const model::RobotModel& m, const dynamics::DynamicsOptions& opt) const {
  Eigen::VectorXd phi = Eigen::VectorXd::Zero(p_);
  for (int k = 0; k < n_; ++k) {
    const auto& j = m.chain.joints[static_cast<std::size_t>(k)];
    phi[k * kPerLink] = j.mass;
    phi.segment<3>(k * kPerLink + 1) = j.firstMoment;
    const Eigen::Matrix3d& I = j.inertiaOrigin;
    phi.segment<6>(k * kPerLink + 4) << I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
  }
  if (actuation_)
    for (int i = 0; i < n_; ++i) {
      const auto& mo = m.joints[static_cast<std::size_t>(i)].motor;
      if (!mo) continue;
      const int c = kPerLink * n_ + kPerJoint * i;
      const double r2 = mo->gearRatio * mo->gearRatio;
      phi[c] = opt.motors ? r2 * mo->rotorInertia : 0;
      phi[c + 1] = (opt.friction ? mo->viscousFriction : 0) + (opt.motors ? r2 * mo->damping : 0);
      phi[c + 2] = opt.friction ? mo->coulombFriction : 0;
    }
  return phi;
}

}  // namespace wb::control
