// SPDX-License-Identifier: Apache-2.0
// Every tracking controller's step, and every NMPC step (both solvers, with and without a
// horizon, boxes and spheres), allocates nothing.
#include <gtest/gtest.h>

#include "CountingAllocator.hpp"
#include "control/ControllerComparison.hpp"
#include "model/RobotLoader.hpp"
#include "nmpc/NmpcMotion.hpp"
#include "nmpc/NmpcTorque.hpp"
#include "nmpc/ObstacleExperiment.hpp"
#include "trajectory/Knots.hpp"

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
      test::AllocationCheck check;
      for (int k = 0; k < 100; ++k) c->step(1e-3, q, qd, ref, tau);
      EXPECT_EQ(check.count(), 0) << name << " " << c->name();
      EXPECT_TRUE(tau.allFinite()) << c->name();
    }
  }
}

TEST(NmpcAllocation, StepsAllocateNothing) {
  auto m = std::make_shared<const model::RobotModel>(model::loadRobot("rv2f"));
  const Eigen::VectorXd q0 = m->readyPose();
  trajectory::Knots k;
  Eigen::VectorXd goal = q0;
  goal[0] += 1.0;
  k.t = {0.0, 1.0};
  k.q = {q0, goal};
  k.qd = k.qdd = {Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6)};
  std::shared_ptr<const trajectory::JointTrajectory> ref = trajectory::approximate(trajectory::Method::Ptp5, k);
  for (nmpc::Solver s : {nmpc::Solver::Powell, nmpc::Solver::LevenbergMarquardt})
    for (const nmpc::Horizon& h : {nmpc::Horizon::none(), nmpc::Horizon::short20ms()}) {
      nmpc::NmpcMotionOptions o;
      o.nmpc.solver = s;
      o.nmpc.horizon = h;
      o.nmpc.budget = 1.0;  // the deadline path runs too
      nmpc::NmpcMotion c(m, ref, nmpc::thesisObstacles(q0), nmpc::thesisSpheres(*m, q0), o);
      Eigen::VectorXd q = q0, qd = Eigen::VectorXd::Constant(6, 0.1), last = q0, qRef(6), qCmd(6);
      engine::MotionInput in{0.0, 3.5e-3, &q, &qd, &last};
      c.start(in);
      c.step(in, qRef, qCmd);  // warm
      test::AllocationCheck check;
      for (int i = 1; i < 50; ++i) {
        in.t = i * 3.5e-3;
        c.step(in, qRef, qCmd);
        q = qCmd;
      }
      EXPECT_EQ(check.count(), 0) << c.name() << " horizon " << h.length;
      EXPECT_TRUE(qCmd.allFinite());
    }
  // With the cameras' feed: taking a new set of spheres each step allocates nothing either.
  {
    nmpc::NmpcMotionOptions o;
    o.nmpc.solver = nmpc::Solver::LevenbergMarquardt;
    o.feed = std::make_shared<world::ObstacleFeed>();
    nmpc::NmpcMotion c(m, ref, {}, {}, o);
    Eigen::VectorXd q = q0, qd = Eigen::VectorXd::Zero(6), last = q0, qRef(6), qCmd(6);
    engine::MotionInput in{0.0, 3.5e-3, &q, &qd, &last};
    c.start(in);
    c.step(in, qRef, qCmd);
    world::ObstacleSet set;
    set.count = 2;
    set.spheres[0] = {0.3, 0.1, 0.3, 0.03};
    set.spheres[1] = {0.2, -0.1, 0.4, 0.05};
    test::AllocationCheck check;
    for (int i = 1; i < 50; ++i) {
      set.spheres[0][0] = 0.3 + 1e-3 * i;  // the cameras move it a little each time
      o.feed->publish(set);
      in.t = i * 3.5e-3;
      c.step(in, qRef, qCmd);
    }
    EXPECT_EQ(check.count(), 0) << "nmpc with the obstacle feed";
    EXPECT_EQ(c.nmpc().cost().sphereCount(), 2);
  }
  // And the torque-level NMPC of the horizon experiment.
  auto st = std::make_shared<const model::RobotModel>(model::loadRobot("stanford"));
  const Eigen::VectorXd s0 = st->readyPose();
  k.q = {s0, s0};
  std::shared_ptr<const trajectory::JointTrajectory> still = trajectory::approximate(trajectory::Method::Ptp5, k);
  nmpc::NmpcOptions o;
  o.solver = nmpc::Solver::LevenbergMarquardt;
  o.horizon = nmpc::Horizon::long90ms();
  nmpc::NmpcTorque c(st, still, {}, {}, o);
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(6), tau(6);
  const control::JointReference none;
  c.step(1e-3, s0, qd, none, tau);
  test::AllocationCheck check;
  for (int i = 0; i < 50; ++i) c.step(1e-3, s0, qd, none, tau);
  EXPECT_EQ(check.count(), 0) << "nmpc torque";
  EXPECT_TRUE(tau.allFinite());
}
