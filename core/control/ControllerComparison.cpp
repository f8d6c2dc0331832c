// SPDX-License-Identifier: Apache-2.0
#include "control/ControllerComparison.hpp"

#include <cmath>

#include "control/IndependentJointPid.hpp"
#include "control/Lqr.hpp"
#include "control/PdNeural.hpp"
#include "control/SlotineLi.hpp"
#include "control/ModelBasedControllers.hpp"
#include "dynamics/Actuation.hpp"
#include "dynamics/MassMatrix.hpp"
#include "trajectory/JointMove.hpp"

namespace wb::control {

bool hasMotors(const model::RobotModel& m) {
  for (const auto& j : m.joints)
    if (!j.motor) return false;
  return true;
}

Eigen::VectorXd sweepTarget(const model::RobotModel& m, const Eigen::VectorXd& start) {
  Eigen::VectorXd target = start;
  for (int i = 0; i < m.dof(); ++i) {
    const auto& l = m.joints[static_cast<std::size_t>(i)].limits;
    const double up = l.max - start[i], down = start[i] - l.min;
    target[i] += up >= down ? up / 3 : -down / 3;
  }
  return target;
}

std::shared_ptr<const trajectory::JointTrajectory> sweepReference(const model::RobotModel& m, const Eigen::VectorXd& start,
                                                                  double speed) {
  return trajectory::jointMove(m, start, sweepTarget(m, start), speed);
}

std::vector<std::unique_ptr<TorqueController>> makeControllers(const model::RobotModel& m, const Eigen::VectorXd& q0, double wn,
                                                               bool modelMotors) {
  const int n = m.dof();
  dynamics::DynamicsOptions model;
  model.motors = modelMotors;
  model.friction = modelMotors;
  model.smoothVelocity = 1e-3;
  dynamics::DynamicsWorkspace ws(m);
  Eigen::MatrixXd M(n, n);
  dynamics::massMatrix(m, q0, ws, M);
  if (modelMotors) dynamics::addReflectedInertia(m, M);
  const Eigen::VectorXd inertia = M.diagonal();
  const JointGains joint = JointGains::fromBandwidth(inertia, wn, 1.0);
  JointGains jointPid = joint;
  jointPid.ki = joint.kp * (wn / 5);  // kd kp = 2 wn^3 m^2 > m ki = wn^3 m^2 / 5: Hurwitz
  const JointGains unit = JointGains::fromBandwidth(Eigen::VectorXd::Ones(n), wn, 1.0);
  JointGains unitPid = unit;
  unitPid.ki = unit.kp * (wn / 5);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2 * n, 2 * n);
  Q.bottomRightCorner(n, n) *= 1.0 / (wn * wn);
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) R(i, i) = 1.0 / (std::pow(wn, 4) * inertia[i] * inertia[i]);

  std::vector<std::unique_ptr<TorqueController>> c;
  c.push_back(std::make_unique<IndependentJointPid>(joint, inertia));
  c.push_back(std::make_unique<IndependentJointPid>(jointPid, inertia));
  c.push_back(std::make_unique<PdGravity>(m, joint));
  c.push_back(std::make_unique<Feedforward>(m, JointGains::fromBandwidth(inertia, wn / 2, 1.0), model));
  c.push_back(std::make_unique<ComputedTorque>(m, unit, model));
  c.push_back(std::make_unique<ComputedTorque>(m, unitPid, model));
  c.push_back(std::make_unique<Lqr>(m, q0, Q, R, model));
  // Adaptive (filtered error), starting from the robot file's parameters.
  const Regressor reg(m, modelMotors, model.smoothVelocity);
  SlotineLiGains ad{Eigen::VectorXd::Constant(n, wn), inertia * (2 * wn), Eigen::VectorXd::Constant(reg.parameters(), 1e-3)};
  c.push_back(std::make_unique<SlotineLi>(m, ad, reg.parametersOf(m, model), modelMotors));
  // PD (kd = 2 wn m, kp = wn^2 m through r = e' + (wn / 2) e) plus a network that learns the rest.
  PdNeuralGains nn;
  nn.lambda = Eigen::VectorXd::Constant(n, wn / 2);
  nn.kv = inertia * (2 * wn);
  nn.hidden = 30;
  nn.learningRate = inertia * 20;  // the output's scale follows each joint's inertia
  c.push_back(std::make_unique<PdNeural>(n, nn));
  return c;
}

Comparison compareControllers(const model::RobotModel& m, const ComparisonOptions& opt) {
  Comparison out;
  const bool motors = hasMotors(m);
  out.plant = motors ? "motors+friction" : "rigid";
  out.start = m.readyPose();
  out.target = sweepTarget(m, out.start);
  const auto move = sweepReference(m, out.start, opt.speed);
  out.duration = move->endTime() + opt.settle;
  TrackingOptions t;
  t.dt = opt.dt;
  t.plant.kind = motors ? sim::PlantKind::Motors : sim::PlantKind::Rigid;
  t.plant.friction = motors;
  t.plant.smoothVelocity = 1e-3;
  t.recordEvery = 10;
  for (auto& c : makeControllers(m, out.start, opt.bandwidth, motors)) {
    ComparisonEntry e;
    e.name = c->name();
    e.result = simulateTracking(m, *c, *move, out.duration, t);
    out.entries.push_back(std::move(e));
  }
  return out;
}

}  // namespace wb::control
