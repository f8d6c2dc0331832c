// SPDX-License-Identifier: Apache-2.0
// The hot kinematics calls (FK, Jacobians) must not touch the heap (CountingAllocator.hpp
// counts every allocation, Eigen's included).
#include <gtest/gtest.h>

#include "CountingAllocator.hpp"

#include "kinematics/ForwardKinematics.hpp"
#include "kinematics/Jacobian.hpp"
#include "model/RobotLoader.hpp"

using namespace wb;

TEST(KinematicsAllocation, ForwardKinematicsAndJacobiansAllocateNothing) {
  for (const char* name : {"rv2f", "stanford", "puma560", "twolink"}) {
    const model::RobotModel m = model::loadRobot(name);
    kinematics::KinematicsWorkspace ws(m);
    Eigen::MatrixXd J(6, m.dof()), Ja(6, m.dof());
    Eigen::VectorXd q = Eigen::VectorXd::Constant(m.dof(), 0.4);
    test::AllocationCheck check;
    double sink = 0;
    for (int k = 0; k < 1000; ++k) {
      q[0] = 0.001 * k;
      kinematics::forwardKinematics(m, q, ws);
      kinematics::geometricJacobian(m, ws, J);
      kinematics::analyticJacobian(m, ws, Ja);
      sink += J(0, 0) + Ja(5, 0) + ws.tool.p.x();
    }
    EXPECT_EQ(check.count(), 0) << name;
    EXPECT_TRUE(std::isfinite(sink));
  }
  EXPECT_TRUE(test::counterCounts());
}
