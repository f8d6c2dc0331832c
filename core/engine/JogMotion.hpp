// SPDX-License-Identifier: Apache-2.0
#pragma once
// Hold-to-move jogging: a joint velocity, or a Cartesian twist of the tool (base or tool
// frame) mapped through the damped least-squares inverse of the Jacobian. The GUI refreshes
// the jog while the button is held; without a refresh for `deadman` seconds it stops.
#include <Eigen/Core>
#include <Eigen/Cholesky>

#include "engine/MotionGenerator.hpp"
#include "kinematics/KinematicsWorkspace.hpp"
#include "model/RobotModel.hpp"

namespace wb::engine {

class JogMotion final : public MotionGenerator {
 public:
  explicit JogMotion(const model::RobotModel& m, double deadman = 0.3);
  const char* name() const noexcept override { return "jog"; }
  void start(const MotionInput& in) noexcept override;
  MotionStatus step(const MotionInput& in, Eigen::VectorXd& qRef, Eigen::VectorXd& qCmd) noexcept override;

  /// Joint jog: velocity (rad/s or m/s) of one axis; the others stand still.
  void jogJoint(int axis, double velocity, double now) noexcept;
  /// Cartesian jog: twist (vx, vy, vz [m/s], wx, wy, wz [rad/s]) of the tool, in the base
  /// frame or in the tool's own frame.
  void jogCartesian(const double twist[6], bool toolFrame, double now) noexcept;
  void stop() noexcept;

 private:
  enum class Mode { Idle, Joint, Cartesian };
  const model::RobotModel& m_;
  double deadman_;
  Mode mode_ = Mode::Idle;
  double lastRefresh_ = 0;
  int axis_ = 0;
  double velocity_ = 0;
  bool toolFrame_ = false;
  Eigen::Matrix<double, 6, 1> twist_;
  Eigen::VectorXd target_, qdot_;
  Eigen::MatrixXd J_;
  Eigen::Matrix<double, 6, 6> JJt_;
  Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt_;
  kinematics::KinematicsWorkspace ws_;
};

}  // namespace wb::engine
