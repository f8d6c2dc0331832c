// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "TestRobots.hpp"
#include "dynamics/EulerLagrange.hpp"
#include "dynamics/ForwardDynamics.hpp"
#include "dynamics/MassMatrix.hpp"
#include "dynamics/NewtonEuler.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "kinematics/Jacobian.hpp"

using namespace wb;
using Eigen::MatrixXd;
using Eigen::VectorXd;

using test::randomState;
using test::scaleOf;
using test::State;

TEST(Dynamics, Puma560GravityIsThePublishedValue) {
  const model::RobotModel m = model::loadRobot("puma560");
  dynamics::DynamicsWorkspace ws(m);
  VectorXd q(6), g(6);
  q << 0, M_PI / 4, M_PI, 0, M_PI / 4, 0;
  dynamics::gravityTorque(m, q, ws, g);
  const double expected[6] = {0, 31.6399, 6.0351, 0, 0.0283, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(g[i], expected[i], 5e-5) << "joint " << i + 1;
}

TEST(Dynamics, NewtonEulerEqualsEulerLagrange) {
  std::mt19937 rng(42);
  for (const auto& name : test::shippedRobots()) {
    const model::RobotModel m = model::loadRobot(name);
    dynamics::DynamicsWorkspace ws(m);
    VectorXd tauNe(m.dof()), tauEl(m.dof()), gNe(m.dof()), gEl(m.dof());
    MatrixXd Dc(m.dof(), m.dof()), Dl(m.dof(), m.dof());
    for (int trial = 0; trial < 50; ++trial) {
      const State s = randomState(m, rng);
      dynamics::inverseDynamics(m, s.q, s.qd, s.qdd, ws, tauNe);
      dynamics::inverseDynamicsLagrange(m, s.q, s.qd, s.qdd, ws, tauEl);
      EXPECT_LT((tauNe - tauEl).cwiseAbs().maxCoeff(), 1e-10 * scaleOf(tauNe)) << name << " trial " << trial;
      dynamics::massMatrix(m, s.q, ws, Dc);
      dynamics::massMatrixLagrange(m, s.q, ws, Dl);
      EXPECT_LT((Dc - Dl).cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, Dc.cwiseAbs().maxCoeff())) << name;
      dynamics::gravityTorque(m, s.q, ws, gNe);
      dynamics::gravityLagrange(m, s.q, ws, gEl);
      EXPECT_LT((gNe - gEl).cwiseAbs().maxCoeff(), 1e-11 * scaleOf(gNe)) << name;
    }
  }
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937 rng(1);
  for (const auto& name : test::shippedRobots()) {
    const model::RobotModel m = model::loadRobot(name);
    dynamics::DynamicsWorkspace ws(m);
    MatrixXd D(m.dof(), m.dof());
    for (int trial = 0; trial < 50; ++trial) {
      dynamics::massMatrix(m, test::randomConfiguration(m, rng), ws, D);
      EXPECT_LT((D - D.transpose()).cwiseAbs().maxCoeff(), 1e-14 * D.cwiseAbs().maxCoeff());
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(D).eigenvalues().minCoeff(), 0.0) << name;
    }
  }
}

TEST(Dynamics, DdotMinusTwoCIsSkewSymmetric) {
  std::mt19937 rng(9);
  for (const auto& name : test::shippedRobots()) {
    const model::RobotModel m = model::loadRobot(name);
    dynamics::DynamicsWorkspace ws(m);
    MatrixXd C(m.dof(), m.dof()), Ddot(m.dof(), m.dof());
    VectorXd c(m.dof());
    for (int trial = 0; trial < 30; ++trial) {
      const State s = randomState(m, rng);
      dynamics::coriolisMatrix(m, s.q, s.qd, ws, C);
      dynamics::massMatrixRate(ws, s.qd, Ddot);
      const MatrixXd N = Ddot - 2 * C;
      EXPECT_LT((N + N.transpose()).cwiseAbs().maxCoeff(), 1e-11 * std::max(1.0, N.cwiseAbs().maxCoeff())) << name;
      const VectorXd x = s.qdd;  // any vector
      EXPECT_NEAR(x.dot(N * x), 0.0, 1e-10 * std::max(1.0, N.norm() * x.squaredNorm()));
      // C qd equals Newton-Euler's Coriolis/centrifugal vector.
      dynamics::coriolisVector(m, s.q, s.qd, ws, c);
      EXPECT_LT((C * s.qd - c).cwiseAbs().maxCoeff(), 1e-10 * scaleOf(c)) << name;
    }
  }
}

TEST(Dynamics, MassMatrixDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(13);
  const double h = 1e-6;
  for (const auto& name : test::shippedRobots()) {
    const model::RobotModel m = model::loadRobot(name);
    dynamics::DynamicsWorkspace ws(m), ws2(m);
    MatrixXd Dp(m.dof(), m.dof()), Dm(m.dof(), m.dof());
    for (int trial = 0; trial < 20; ++trial) {
      const VectorXd q = test::randomConfiguration(m, rng);
      dynamics::linkJacobians(m, q, ws);
      dynamics::massMatrixDerivatives(m, ws);
      for (int k = 0; k < m.dof(); ++k) {
        VectorXd qp = q, qm = q;
        qp[k] += h;
        qm[k] -= h;
        dynamics::massMatrix(m, qp, ws2, Dp);
        dynamics::massMatrix(m, qm, ws2, Dm);
        const MatrixXd fd = (Dp - Dm) / (2 * h);
        EXPECT_LT((ws.dD[k] - fd).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, fd.cwiseAbs().maxCoeff()))
            << name << " dD/dq" << k + 1;
      }
    }
  }
}

TEST(Dynamics, GravityIsTheGradientOfPotentialEnergy) {
  std::mt19937 rng(21);
  const double h = 1e-6;
  for (const auto& name : test::shippedRobots()) {
    const model::RobotModel m = model::loadRobot(name);
    dynamics::DynamicsWorkspace ws(m);
    VectorXd g(m.dof());
    auto potential = [&](const VectorXd& q) {
      kinematics::KinematicsWorkspace k(m);
      kinematics::forwardKinematics(m, q, k);
      double V = 0;
      for (int l = 0; l < m.dof(); ++l)
        V -= m.links[l + 1].mass * m.gravity.dot(k.frames[l + 1].p + k.frames[l + 1].R * m.links[l + 1].com);
      return V;
    };
    for (int trial = 0; trial < 20; ++trial) {
      const VectorXd q = test::randomConfiguration(m, rng);
      dynamics::gravityTorque(m, q, ws, g);
      for (int k = 0; k < m.dof(); ++k) {
        VectorXd qp = q, qm = q;
        qp[k] += h;
        qm[k] -= h;
        EXPECT_NEAR(g[k], (potential(qp) - potential(qm)) / (2 * h), 1e-6 * scaleOf(g)) << name;
      }
    }
  }
}

TEST(Dynamics, ForwardDynamicsInvertsInverseDynamics) {
  std::mt19937 rng(5);
  for (const auto& name : test::shippedRobots()) {
    const model::RobotModel m = model::loadRobot(name);
    dynamics::DynamicsWorkspace ws(m);
    VectorXd tau(m.dof()), qdd(m.dof());
    for (const bool extras : {false, true}) {
      dynamics::DynamicsOptions opt;
      opt.motors = opt.friction = extras;
      opt.smoothVelocity = extras ? 0.01 : 0.0;
      for (int trial = 0; trial < 30; ++trial) {
        const State s = randomState(m, rng);
        dynamics::inverseDynamicsFull(m, s.q, s.qd, s.qdd, opt, ws, tau);
        ASSERT_TRUE(dynamics::forwardDynamics(m, s.q, s.qd, tau, opt, ws, qdd));
        EXPECT_LT((qdd - s.qdd).cwiseAbs().maxCoeff(), 1e-8) << name << (extras ? " with motors and friction" : "");
      }
    }
  }
}

TEST(Dynamics, ExternalWrenchMapsThroughTheJacobianTranspose) {
  std::mt19937 rng(17);
  const model::RobotModel m = model::loadRobot("rv2f");
  dynamics::DynamicsWorkspace ws(m);
  VectorXd t0(6), t1(6);
  MatrixXd J(6, 6);
  for (int trial = 0; trial < 10; ++trial) {
    const State s = randomState(m, rng);
    dynamics::Wrench w;
    w.force = {3, -2, 5};
    w.moment = {0.5, 0.1, -0.3};
    dynamics::inverseDynamics(m, s.q, s.qd, s.qdd, m.gravity, ws, t0);
    dynamics::inverseDynamics(m, s.q, s.qd, s.qdd, m.gravity, ws, t1, &w);
    kinematics::geometricJacobian(m, ws.kin, J);
    Eigen::Matrix<double, 6, 1> wv;
    wv << w.force, w.moment;
    EXPECT_LT((t1 - t0 + J.transpose() * wv).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(Dynamics, ConfigurableGravity) {
  const model::RobotModel m = model::loadRobot("twolink");
  dynamics::DynamicsWorkspace ws(m);
  VectorXd tau(2);
  const VectorXd z = VectorXd::Zero(2);
  dynamics::inverseDynamics(m, z, z, z, Eigen::Vector3d(0, -9.81, 0), ws, tau);
  EXPECT_NEAR(tau[0], 9.81 * (1 * 1 + 1 * 2), 1e-12);  // both tip masses on a horizontal arm
  EXPECT_NEAR(tau[1], 9.81 * 1, 1e-12);
  dynamics::inverseDynamics(m, z, z, z, Eigen::Vector3d(0, 0, -9.81), ws, tau);  // gravity along the joint axes
  EXPECT_NEAR(tau.norm(), 0.0, 1e-12);
}
