// SPDX-License-Identifier: Apache-2.0
// Every per-step dynamics and simulation call runs without touching the heap.
#include <gtest/gtest.h>

#include "CountingAllocator.hpp"

#include "dynamics/EulerLagrange.hpp"
#include "dynamics/FeedbackLinearization.hpp"
#include "dynamics/ForwardDynamics.hpp"
#include "dynamics/MassMatrix.hpp"
#include "dynamics/NewtonEuler.hpp"
#include "model/RobotLoader.hpp"
#include "sim/Plant.hpp"

using namespace wb;
using Eigen::VectorXd;

TEST(DynamicsAllocation, PerStepCallsAllocateNothing) {
  for (const char* name : {"rv2f", "stanford", "puma560"}) {
    const model::RobotModel m = model::loadRobot(name);
    const int n = m.dof();
    dynamics::DynamicsWorkspace ws(m);
    VectorXd q = VectorXd::Constant(n, 0.5), qd = VectorXd::Constant(n, 0.2), qdd = VectorXd::Constant(n, -0.1);
    VectorXd tau(n), out(n);
    Eigen::MatrixXd D(n, n), C(n, n);
    dynamics::DynamicsOptions opt;
    opt.motors = opt.friction = true;
    sim::PlantOptions po;
    po.kind = m.joints[0].motor ? sim::PlantKind::Motors : sim::PlantKind::Rigid;
    po.method = sim::Method::Ode5;
    po.substeps = 2;
    sim::Plant plant(m, po);
    plant.reset(q, qd);
    dynamics::FeedbackLinearization flJoint(m, dynamics::OutputMap::Joints, 100, 20);
    dynamics::FeedbackLinearization flTool(m, dynamics::OutputMap::ToolPosition, 100, 20);
    const VectorXd s3 = VectorXd::Constant(3, 0.3), z3 = VectorXd::Zero(3);
    test::AllocationCheck check;
    for (int k = 0; k < 50; ++k) {
      q[0] = 0.01 * k;
      dynamics::inverseDynamics(m, q, qd, qdd, ws, tau);
      dynamics::inverseDynamicsFull(m, q, qd, qdd, opt, ws, tau);
      dynamics::massMatrix(m, q, ws, D);
      dynamics::gravityTorque(m, q, ws, out);
      dynamics::coriolisVector(m, q, qd, ws, out);
      dynamics::coriolisMatrix(m, q, qd, ws, C);
      dynamics::inverseDynamicsLagrange(m, q, qd, qdd, ws, out);
      ASSERT_TRUE(dynamics::forwardDynamics(m, q, qd, tau, opt, ws, out));
      plant.step(tau, 0.001);
      flJoint.torque(q, qd, qdd, qd, qdd, out);
      flTool.torque(q, qd, s3, z3, z3, out);
    }
    EXPECT_EQ(check.count(), 0) << name;
    EXPECT_TRUE(out.allFinite() && plant.healthy());
  }
  EXPECT_TRUE(test::counterCounts());
}
