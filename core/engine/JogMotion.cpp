// SPDX-License-Identifier: Apache-2.0
#include "engine/JogMotion.hpp"

#include "kinematics/ForwardKinematics.hpp"
#include "kinematics/Jacobian.hpp"

namespace wb::engine {

JogMotion::JogMotion(const model::RobotModel& m, double deadman)
    : m_(m), deadman_(deadman), target_(Eigen::VectorXd::Zero(m.dof())), qdot_(Eigen::VectorXd::Zero(m.dof())), J_(6, m.dof()),
      ws_(m) {
  twist_.setZero();
}

void JogMotion::start(const MotionInput& in) noexcept { target_ = *in.lastCommand; }

void JogMotion::jogJoint(int axis, double velocity, double now) noexcept {
  if (axis < 0 || axis >= m_.dof()) return;
  mode_ = Mode::Joint;
  axis_ = axis;
  velocity_ = velocity;
  lastRefresh_ = now;
}

void JogMotion::jogCartesian(const double twist[6], bool toolFrame, double now) noexcept {
  mode_ = Mode::Cartesian;
  for (int i = 0; i < 6; ++i) twist_[i] = twist[i];
  toolFrame_ = toolFrame;
  lastRefresh_ = now;
}

void JogMotion::stop() noexcept { mode_ = Mode::Idle; }

MotionStatus JogMotion::step(const MotionInput& in, Eigen::VectorXd& qRef, Eigen::VectorXd& qCmd) noexcept {
  if (mode_ != Mode::Idle && in.t - lastRefresh_ > deadman_) mode_ = Mode::Idle;  // button released or GUI gone
  qdot_.setZero();
  if (mode_ == Mode::Joint) {
    qdot_[axis_] = velocity_;
  } else if (mode_ == Mode::Cartesian) {
    // Linearise at the commanded pose so the jog is smooth whatever the servo lag.
    kinematics::forwardKinematics(m_, *in.lastCommand, ws_);
    kinematics::geometricJacobian(m_, ws_, J_);
    Eigen::Matrix<double, 6, 1> v = twist_;
    if (toolFrame_) {
      const Eigen::Matrix3d& R = ws_.tool.R;
      v.head<3>() = R * twist_.head<3>();
      v.tail<3>() = R * twist_.tail<3>();
    }
    // qdot = J^T (J J^T + lambda^2 I)^-1 v; the damping keeps speeds bounded near singularities.
    constexpr double kLambda = 0.02;
    JJt_.noalias() = J_ * J_.transpose();
    JJt_.diagonal().array() += kLambda * kLambda;
    ldlt_.compute(JJt_);
    const Eigen::Matrix<double, 6, 1> y = ldlt_.solve(v);
    qdot_.noalias() = J_.transpose() * y;
  }
  // Continue from what safety let through, so a clamped command never builds up a lead.
  target_ = *in.lastCommand + qdot_ * in.dt;
  for (int i = 0; i < m_.dof(); ++i) {
    const auto& lim = m_.joints[static_cast<std::size_t>(i)].limits;
    if (target_[i] < lim.min) target_[i] = lim.min;
    if (target_[i] > lim.max) target_[i] = lim.max;
  }
  qRef = target_;
  qCmd = target_;
  return MotionStatus::Running;
}

}  // namespace wb::engine
