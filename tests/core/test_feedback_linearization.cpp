// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include "TestRobots.hpp"
#include "dynamics/FeedbackLinearization.hpp"
#include "kinematics/BiasAcceleration.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "kinematics/Jacobian.hpp"
#include "sim/Plant.hpp"

using namespace wb;
using Eigen::VectorXd;

TEST(FeedbackLinearization, ToolBiasAccelerationMatchesFiniteDifferences) {
  std::mt19937 rng(4);
  const double h = 1e-6;
  for (const auto& name : test::shippedRobots()) {
    const model::RobotModel m = model::loadRobot(name);
    dynamics::DynamicsWorkspace ws(m);
    VectorXd y(3), bias(3);
    Eigen::MatrixXd Jp(3, m.dof()), Jm(3, m.dof());
    for (int trial = 0; trial < 20; ++trial) {
      const VectorXd q = test::randomConfiguration(m, rng);
      VectorXd qd(m.dof());
      for (int i = 0; i < m.dof(); ++i) qd[i] = std::sin(1.0 + i + trial);
      dynamics::outputBiasAcceleration(m, dynamics::OutputMap::ToolPosition, q, qd, ws, bias);
      // Jdot qd = d/dt (J(q(t)) qd) along q(t) = q + t qd.
      dynamics::outputMap(m, dynamics::OutputMap::ToolPosition, q + h * qd, ws, y, Jp);
      dynamics::outputMap(m, dynamics::OutputMap::ToolPosition, q - h * qd, ws, y, Jm);
      const VectorXd fd = (Jp - Jm) * qd / (2 * h);
      EXPECT_LT((bias - fd).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, fd.norm())) << name;
    }
  }
}

TEST(FeedbackLinearization, JointErrorFollowsTheLinearSecondOrderLaw) {
  const model::RobotModel m = model::loadRobot("puma560");
  const double kp = 100, kd = 20;  // critically damped: e(t) = (e0 + (de0 + 10 e0) t) exp(-10 t)
  dynamics::FeedbackLinearization fl(m, dynamics::OutputMap::Joints, kp, kd);
  sim::PlantOptions opt;
  opt.method = sim::Method::Ode5;
  sim::Plant plant(m, opt);
  const VectorXd offset = VectorXd::Constant(6, 0.05);
  VectorXd s(6), sd(6), sdd(6), tau(6);
  auto reference = [&](double t) {
    for (int i = 0; i < 6; ++i) {
      const double w = 1.0 + 0.3 * i;
      s[i] = 0.3 * std::sin(w * t);
      sd[i] = 0.3 * w * std::cos(w * t);
      sdd[i] = -0.3 * w * w * std::sin(w * t);
    }
  };
  reference(0);
  plant.reset(s + offset, sd);
  const double dt = 1e-4;
  // The torque is held over each step, so compare with the law to the step's order.
  for (int k = 0; k < 5000; ++k) {
    reference(k * dt);
    fl.torque(plant.q(), plant.qd(), s, sd, sdd, tau);
    plant.step(tau, dt);
  }
  reference(0.5);
  const double t = 0.5, expected = (0.05 + 10 * 0.05 * t) * std::exp(-10 * t);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(plant.q()[i] - s[i], expected, 2e-4) << "joint " << i + 1;
}

TEST(FeedbackLinearization, ToolPositionConvergesToTheReference) {
  const model::RobotModel m = model::loadRobot("rv2f");
  dynamics::FeedbackLinearization fl(m, dynamics::OutputMap::ToolPosition, 400, 40);
  sim::Plant plant(m, {});
  VectorXd q0(6);
  q0 << 0.1, 0.4, 1.2, 0.2, 0.6, 0.1;
  plant.reset(q0, VectorXd::Zero(6));
  dynamics::DynamicsWorkspace ws(m);
  VectorXd y(3), tau(6);
  Eigen::MatrixXd J(3, 6);
  dynamics::outputMap(m, dynamics::OutputMap::ToolPosition, q0, ws, y, J);
  const VectorXd target = y + Eigen::Vector3d(0.03, -0.02, 0.04);
  const VectorXd zero = VectorXd::Zero(3);
  for (int k = 0; k < 2000; ++k) {
    fl.torque(plant.q(), plant.qd(), target, zero, zero, tau);
    plant.step(tau, 5e-4);
  }
  dynamics::outputMap(m, dynamics::OutputMap::ToolPosition, plant.q(), ws, y, J);
  EXPECT_LT((y - target).norm(), 1e-5);
}

TEST(FeedbackLinearization, RejectsUnstableGains) {
  const model::RobotModel m = model::loadRobot("twolink");
  EXPECT_THROW(dynamics::FeedbackLinearization(m, dynamics::OutputMap::Joints, -1, 5), std::invalid_argument);
  EXPECT_THROW(dynamics::FeedbackLinearization(m, dynamics::OutputMap::Joints, 10, 0), std::invalid_argument);
}

TEST(BiasAcceleration, SixDimensionalToolBiasMatchesFiniteDifferences) {
  std::mt19937 rng(6);
  const double h = 1e-6;
  for (const auto& name : test::shippedRobots()) {
    const model::RobotModel m = model::loadRobot(name);
    kinematics::KinematicsWorkspace ws(m);
    Eigen::MatrixXd Jp(6, m.dof()), Jm(6, m.dof());
    for (int trial = 0; trial < 20; ++trial) {
      const VectorXd q = test::randomConfiguration(m, rng);
      VectorXd qd(m.dof());
      for (int i = 0; i < m.dof(); ++i) qd[i] = std::cos(2.0 + i + trial);
      kinematics::forwardKinematics(m, q, ws);
      const Eigen::Matrix<double, 6, 1> bias = kinematics::toolBiasAcceleration(m, ws, qd);
      kinematics::forwardKinematics(m, q + h * qd, ws);
      kinematics::geometricJacobian(m, ws, Jp);
      kinematics::forwardKinematics(m, q - h * qd, ws);
      kinematics::geometricJacobian(m, ws, Jm);
      const VectorXd fd = (Jp - Jm) * qd / (2 * h);  // d/dt (J qd) along q(t) = q + t qd
      EXPECT_LT((bias - fd).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, fd.norm())) << name;
    }
  }
}
