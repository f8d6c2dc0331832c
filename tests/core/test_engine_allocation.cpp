// SPDX-License-Identifier: Apache-2.0
// The engine cycle allocates nothing: trajectory following, joint and Cartesian jog, stops,
// the safety filter and the MELFA packets. And the counter sees what it must rule out.
#include <gtest/gtest.h>

#include <limits>

#include "CountingAllocator.hpp"
#include "EngineTestSupport.hpp"
#include "engine/FollowTrajectory.hpp"
#include "engine/Safety.hpp"
#include "link/MelfaPacket.hpp"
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
  {
    test::AllocationCheck check;
    e->runCycles(400);
    EXPECT_EQ(check.count(), 0) << "following a trajectory";
  }

  const auto jogJ = EngineCommand::jogJoint(2, 0.3);
  const auto jogC = EngineCommand::jogCartesian({0.01, 0, 0, 0, 0, 0.1}, true);
  const auto estop = EngineCommand::simple(EngineCommand::Type::EStop);
  const auto reset = EngineCommand::simple(EngineCommand::Type::ResetStop);
  ASSERT_TRUE(e->post(jogJ));
  ASSERT_TRUE(e->post(jogC));
  ASSERT_TRUE(e->post(estop));
  ASSERT_TRUE(e->post(reset));
  {
    test::AllocationCheck check;
    e->runCycles(200);
    EXPECT_EQ(check.count(), 0) << "jog, E-stop, reset";
  }
  engine::CycleSample s;
  while (e->samples().tryPop(s)) {
  }
}

TEST(EngineAllocation, SafetyFilterAndMelfaPacketsAllocateNothing) {
  const auto m = test::rv2f();
  engine::SafetyFilter f(engine::SafetyLimits::fromModel(*m), 3.5e-3);
  const Eigen::VectorXd start = test::rv2fStart();
  Eigen::VectorXd desired = start, command(6), lastGood = start;
  f.reset(start);
  link::MelfaPacket out, back;
  out.command = link::melfa::kMove;
  out.sendType = out.recvType = link::melfa::kJoint;
  std::uint8_t bytes[196];
  std::uint16_t flags = 0;
  int decoded = 0;
  {
    test::AllocationCheck check;
    for (int k = 0; k < 500; ++k) {
      desired[k % 6] = start[k % 6] + (k % 7 == 0 ? 5.0 : 0.02 * k);  // some far beyond the limits
      if (k == 250) desired[1] = std::numeric_limits<double>::quiet_NaN();
      flags |= f.apply(desired, command);
      if (f.plausibleFeedback(command, lastGood, 1) && f.feedbackOutsideLimits(command) < 0) lastGood = command;
      for (int i = 0; i < 6; ++i) out.dat.setJoint(i, static_cast<float>(command[i]));
      link::encode(out, bytes);
      decoded += link::decode(bytes, sizeof bytes, back) == link::DecodeStatus::Ok;
    }
    f.hold(command);
    EXPECT_EQ(check.count(), 0) << "safety filter and MELFA packets";
  }
  EXPECT_NE(flags, 0) << "the filter clamped something";
  EXPECT_EQ(decoded, 500);
  EXPECT_TRUE(command.allFinite());
}

volatile double sink = 0;  // keeps the temporaries below from being optimised away

// The net must see what it rules out: a VectorXd temporary (Eigen allocates through
// malloc, which operator new counting alone would miss).
TEST(AllocationCounter, SeesAnEigenTemporary) {
  ASSERT_TRUE(test::counterCounts());
  const Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(40, 0.0, 1.0), b = Eigen::VectorXd::Ones(40);
  if (test::countsMalloc()) {
    const long before = test::allocations();
    const Eigen::VectorXd t = a + 2.0 * b;  // one heap block
    sink = t[3];
    EXPECT_GE(test::allocations() - before, 1) << "a VectorXd temporary went uncounted";
  }
  bool eigenChecks = false;
#if defined(EIGEN_RUNTIME_NO_MALLOC) && !defined(NDEBUG)
  eigenChecks = true;
  // Where Eigen's own check is on (the sanitizer builds), a measured region aborts on it.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        test::AllocationCheck check;
        const Eigen::VectorXd t = a + 2.0 * b;
        sink = t[3];
      },
      "heap allocation is forbidden");
#endif
  EXPECT_TRUE(test::countsMalloc() || eigenChecks) << "this build has neither net";
}
