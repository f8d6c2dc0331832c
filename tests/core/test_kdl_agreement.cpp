// SPDX-License-Identifier: Apache-2.0
// A second, independent implementation: Orocos KDL's forward kinematics and Jacobian must
// agree with ours on every shipped robot.
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "KdlChain.hpp"
#include "TestRobots.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "kinematics/Jacobian.hpp"

using namespace wb;

TEST(KdlAgreement, ForwardKinematicsAndJacobianMatchKdl) {
  std::mt19937 rng(3);
  for (const auto& name : test::shippedRobots()) {
    const model::RobotModel m = model::loadRobot(name);
    const KDL::Chain chain = bench::toKdlChain(m);
    ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), m.dof());
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainJntToJacSolver jac(chain);
    kinematics::KinematicsWorkspace ws(m);
    Eigen::MatrixXd J(6, m.dof());
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      kinematics::forwardKinematics(m, q, ws);
      kinematics::geometricJacobian(m, ws, J);
      KDL::Frame f;
      ASSERT_GE(fk.JntToCart(bench::toKdl(q), f), 0);
      KDL::Jacobian Jk(m.dof());
      ASSERT_GE(jac.JntToJac(bench::toKdl(q), Jk), 0);
      for (int r = 0; r < 3; ++r) {
        EXPECT_NEAR(f.p(r), ws.tool.p[r], 1e-12) << name;
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(f.M(r, c), ws.tool.R(r, c), 1e-12) << name;
      }
      EXPECT_LT((Jk.data - J).cwiseAbs().maxCoeff(), 1e-12) << name << " trial " << trial;
    }
  }
}
