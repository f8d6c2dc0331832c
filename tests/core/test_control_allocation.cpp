// Every tracking controller's step allocates nothing.
#include <gtest/gtest.h>

#include "CountingAllocator.hpp"
#include "control/ControllerComparison.hpp"
#include "model/RobotLoader.hpp"

using namespace wb;

TEST(ControlAllocation, StepsAllocateNothing) {
  ASSERT_TRUE(test::counterCounts());
  for (const char* name : {"puma560", "rv2f"}) {
    const auto m = model::loadRobot(name);
    const bool motors = std::string(name) == "puma560";
    auto controllers = control::makeControllers(m, m.readyPose(), 25, motors);
    ASSERT_EQ(controllers.size(), 9u);
    const Eigen::VectorXd q = m.readyPose(), qd = Eigen::VectorXd::Constant(m.dof(), 0.1);
    const Eigen::VectorXd qr = (q.array() + 0.05).matrix(), qdr = Eigen::VectorXd::Constant(m.dof(), 0.2),
                          qddr = Eigen::VectorXd::Constant(m.dof(), -0.3);
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.dof());
    const control::JointReference ref{&qr, &qdr, &qddr};
    for (auto& c : controllers) {
      c->step(1e-3, q, qd, ref, tau);  // warm
      const long before = test::allocations();
      for (int k = 0; k < 100; ++k) c->step(1e-3, q, qd, ref, tau);
      EXPECT_EQ(test::allocations() - before, 0) << name << " " << c->name();
      EXPECT_TRUE(tau.allFinite()) << c->name();
    }
  }
}
