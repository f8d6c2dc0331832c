// SPDX-License-Identifier: Apache-2.0
// A second, independent implementation: Orocos KDL's inverse dynamics and mass matrix must
// agree with ours on every shipped robot. Built only when KDL is found (test_dynamics has
// the rest of the dynamics tests and is always built).
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>

#include "KdlChain.hpp"
#include "TestRobots.hpp"
#include "dynamics/MassMatrix.hpp"
#include "dynamics/NewtonEuler.hpp"

using namespace wb;
using Eigen::MatrixXd;
using Eigen::VectorXd;

using test::randomState;
using test::scaleOf;
using test::State;

TEST(Dynamics, AgreesWithKdl) {
  std::mt19937 rng(3);
  for (const auto& name : test::shippedRobots()) {
    const model::RobotModel m = model::loadRobot(name);
    const KDL::Chain chain = bench::toKdlChain(m);
    const KDL::Vector g(m.gravity.x(), m.gravity.y(), m.gravity.z());
    KDL::ChainIdSolver_RNE rne(chain, g);
    KDL::ChainDynParam dyn(chain, g);
    dynamics::DynamicsWorkspace ws(m);
    VectorXd tau(m.dof());
    MatrixXd D(m.dof(), m.dof());
    for (int trial = 0; trial < 20; ++trial) {
      const State s = randomState(m, rng);
      KDL::JntArray tk(m.dof());
      KDL::Wrenches fext(chain.getNrOfSegments(), KDL::Wrench::Zero());
      ASSERT_GE(rne.CartToJnt(bench::toKdl(s.q), bench::toKdl(s.qd), bench::toKdl(s.qdd), fext, tk), 0);
      dynamics::inverseDynamics(m, s.q, s.qd, s.qdd, ws, tau);
      EXPECT_LT((tk.data - tau).cwiseAbs().maxCoeff(), 1e-9 * scaleOf(tau)) << name;
      KDL::JntSpaceInertiaMatrix Mk(m.dof());
      ASSERT_GE(dyn.JntToMass(bench::toKdl(s.q), Mk), 0);
      dynamics::massMatrix(m, s.q, ws, D);
      EXPECT_LT((Mk.data - D).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, D.cwiseAbs().maxCoeff())) << name;
    }
  }
}
