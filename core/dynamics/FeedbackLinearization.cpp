// SPDX-License-Identifier: Apache-2.0
#include "dynamics/FeedbackLinearization.hpp"

#include <stdexcept>

#include "dynamics/NewtonEuler.hpp"
#include "kinematics/BiasAcceleration.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "kinematics/Jacobian.hpp"

namespace wb::dynamics {

void outputMap(const model::RobotModel& m, OutputMap h, const Eigen::Ref<const Eigen::VectorXd>& q, DynamicsWorkspace& ws,
               Eigen::Ref<Eigen::VectorXd> y, Eigen::Ref<Eigen::MatrixXd> J) noexcept {
  if (h == OutputMap::Joints) {
    y = q;
    J.setIdentity();
    return;
  }
  kinematics::forwardKinematics(m, q, ws.kin);
  y = ws.kin.tool.p;
  const auto& k = ws.kin;
  for (int i = 0; i < m.dof(); ++i)
    J.col(i) = m.joints[i].revolute() ? Eigen::Vector3d(k.axisDir[i].cross(k.tool.p - k.axisPoint[i])) : k.axisDir[i];
}

void outputBiasAcceleration(const model::RobotModel& m, OutputMap h, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& qd, DynamicsWorkspace& ws,
                            Eigen::Ref<Eigen::VectorXd> out) noexcept {
  if (h == OutputMap::Joints) {
    out.setZero();
    return;
  }
  kinematics::forwardKinematics(m, q, ws.kin, false);
  out = kinematics::toolBiasAcceleration(m, ws.kin, qd).head<3>();
}

FeedbackLinearization::FeedbackLinearization(const model::RobotModel& m, OutputMap h, double kp, double kd)
    // The solver is sized here, not assigned later: Eigen's sized LDLT leaves its status
    // unset, and moving one copies that indeterminate value (UBSan reports it).
    : m_(m), h_(h), kp_(kp), kd_(kd), ws_(m), solver_(h == OutputMap::Joints ? m.dof() : 3) {
  if (!(kp > 0) || !(kd > 0))
    throw std::invalid_argument("feedback linearisation: Kp and Kd must be positive (got " + std::to_string(kp) + ", " +
                                std::to_string(kd) + ") for y'' + Kd y' + Kp y = 0 to be stable");
  const int p = h == OutputMap::Joints ? m.dof() : 3;
  y_.resize(p);
  bias_.resize(p);
  v_.resize(p);
  qddStar_.resize(m.dof());
  J_.resize(p, m.dof());
  JJt_.resize(p, p);
}

void FeedbackLinearization::torque(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                                   const Eigen::Ref<const Eigen::VectorXd>& s, const Eigen::Ref<const Eigen::VectorXd>& sd,
                                   const Eigen::Ref<const Eigen::VectorXd>& sdd, Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  outputMap(m_, h_, q, ws_, y_, J_);
  outputBiasAcceleration(m_, h_, q, qd, ws_, bias_);
  // v = s'' - Kd (J qd - s') - Kp (h - s) - Jdot qd: the wanted J qdd.
  v_.noalias() = J_ * qd;
  v_ = sdd - kd_ * (v_ - sd) - kp_ * (y_ - s) - bias_;
  if (h_ == OutputMap::Joints) {
    qddStar_ = v_;
  } else {  // minimum-norm qdd with J qdd = v (J J^T is 3x3)
    JJt_.noalias() = J_ * J_.transpose();
    solver_.compute(JJt_);
    solver_.solveInPlace(v_);
    qddStar_.noalias() = J_.transpose() * v_;
  }
  inverseDynamics(m_, q, qd, qddStar_, m_.gravity, ws_, tau);
}

}  // namespace wb::dynamics
