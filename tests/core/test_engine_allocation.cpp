// SPDX-License-Identifier: Apache-2.0
// The engine cycle allocates nothing: trajectory following, joint and Cartesian jog, stops.
#include <gtest/gtest.h>

#include "CountingAllocator.hpp"
#include "EngineTestSupport.hpp"
#include "engine/FollowTrajectory.hpp"
#include "trajectory/JointMove.hpp"

using namespace wb;
using engine::EngineCommand;

TEST(EngineAllocation, CyclesAllocateNothing) {
  ASSERT_TRUE(test::counterCounts());
  auto e = test::virtualEngine();
  Eigen::VectorXd target = test::rv2fStart();
  target[0] += 1.0;
  auto move = std::make_shared<engine::FollowTrajectory>(
      std::shared_ptr<const trajectory::JointTrajectory>(trajectory::jointMove(*test::rv2f(), test::rv2fStart(), target)));
  ASSERT_TRUE(e->post(EngineCommand::run(move)));
  move.reset();
  e->runCycles(5);  // first cycles may touch lazily-initialised state
  long before = test::allocations();
  e->runCycles(400);
  EXPECT_EQ(test::allocations() - before, 0) << "following a trajectory";

  const auto jogJ = EngineCommand::jogJoint(2, 0.3);
  const auto jogC = EngineCommand::jogCartesian({0.01, 0, 0, 0, 0, 0.1}, true);
  const auto estop = EngineCommand::simple(EngineCommand::Type::EStop);
  const auto reset = EngineCommand::simple(EngineCommand::Type::ResetStop);
  ASSERT_TRUE(e->post(jogJ));
  ASSERT_TRUE(e->post(jogC));
  ASSERT_TRUE(e->post(estop));
  ASSERT_TRUE(e->post(reset));
  before = test::allocations();
  e->runCycles(200);
  EXPECT_EQ(test::allocations() - before, 0) << "jog, E-stop, reset";
  engine::CycleSample s;
  while (e->samples().tryPop(s)) {
  }
}
