// SPDX-License-Identifier: Apache-2.0
// Small shared pieces of core: the error shape, the percentile summary (against hand-counted
// nearest ranks), *Run trajectory* as one motion on a virtual-time engine, and the live NMPC's
// refusals.
#include <gtest/gtest.h>

#include <numeric>
#include <random>

#include "EngineTestSupport.hpp"
#include "engine/TrajectoryRun.hpp"
#include "model/ModelError.hpp"
#include "control/ControllerComparison.hpp"
#include "nmpc/LiveNmpc.hpp"
#include "trajectory/JointMove.hpp"
#include "util/Error.hpp"
#include "util/Printable.hpp"
#include "util/Statistics.hpp"

using namespace wb;

TEST(Error, NamesFileFieldAndReasonThatApply) {
  EXPECT_STREQ(Error("a.json", "/joints/2", "no limits").what(), "a.json: /joints/2: no limits");
  EXPECT_STREQ(Error("a.json", "", "cannot be read").what(), "a.json: cannot be read");
  EXPECT_STREQ(Error("just why").what(), "just why");
  const model::ModelError m("", "/name", "want a string");
  EXPECT_STREQ(m.what(), "<robot>: /name: want a string");
  EXPECT_EQ(m.jsonPath(), "/name");
  const Error& base = m;  // every refusal of core is caught as one type
  EXPECT_EQ(base.reason(), "want a string");
}

TEST(Printable, KeepsUtf8AndEscapesWhatJsonAndTheGuiCannotCarry) {
  using util::isPrintable;
  using util::printable;
  const std::string fine = "joint 'J\xc5\x82okie\xc4\x87' at 90\xc2\xb0\tok";  // Polish letters, a degree sign, a tab
  EXPECT_TRUE(isPrintable(fine));
  EXPECT_EQ(printable(fine), fine);
  EXPECT_EQ(printable("a\x80" "b"), "a\\x80b");                 // a lone continuation byte
  EXPECT_EQ(printable("\xc3\x28"), "\\xc3(");                  // a lead byte without its continuation
  EXPECT_EQ(printable("\xed\xa0\x80"), "\\xed\\xa0\\x80");     // a UTF-16 surrogate
  EXPECT_EQ(printable("\xe0\x80\xaf"), "\\xe0\\x80\\xaf");     // an overlong '/'
  EXPECT_EQ(printable("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");  // beyond U+10FFFF
  EXPECT_EQ(printable(std::string("a\0b\x1b[1m\n", 8)), "a\\x00b\\x1b[1m\\x0a");
  EXPECT_FALSE(isPrintable("\xff"));
  const std::string big = std::string(5000, 'x') + "\xff";
  const std::string cut = printable(big, 100);
  EXPECT_EQ(cut, std::string(100, 'x') + "... (5001 bytes)");
  // A cut never splits a character: 99 ASCII bytes, then a two-byte letter that does not fit whole.
  const std::string atBoundary = printable(std::string(99, 'x') + "\xc5\x82" + std::string(10, 'y'), 100);
  EXPECT_TRUE(isPrintable(atBoundary)) << atBoundary;
  // Every wb::Error is printable whatever it quotes.
  const Error e("f\xffile.json", "/name", "'\xc3' is not a name");
  EXPECT_TRUE(isPrintable(e.what())) << e.what();
  EXPECT_EQ(std::string(e.what()), "f\\xffile.json: /name: '\\xc3' is not a name");
}

TEST(Statistics, NearestRankPercentilesAgainstHandCountedRanks) {
  std::vector<double> v(1000);
  std::iota(v.begin(), v.end(), 1.0);  // 1..1000
  std::shuffle(v.begin(), v.end(), std::mt19937(3));
  const util::Percentiles p = util::percentiles(v);
  EXPECT_EQ(p.count, 1000u);
  EXPECT_DOUBLE_EQ(p.min, 1);
  EXPECT_DOUBLE_EQ(p.max, 1000);
  EXPECT_DOUBLE_EQ(p.mean, 500.5);
  EXPECT_DOUBLE_EQ(p.p50, 500);  // rank ceil(0.5 * 1000) = 500
  EXPECT_DOUBLE_EQ(p.p99, 990);
  EXPECT_DOUBLE_EQ(p.p999, 999);
  EXPECT_DOUBLE_EQ(util::nearestRank({4.0}, 0.99), 4.0);
  EXPECT_DOUBLE_EQ(util::nearestRank({1, 2, 3}, 0.0), 1.0);
  EXPECT_EQ(util::percentiles({}).count, 0u);
}

TEST(TrajectoryRun, MovesToTheStartThenFollowsToTheEnd) {
  auto e = test::virtualEngine();
  const auto m = test::rv2f();
  Eigen::VectorXd a = test::rv2fStart(), b = a;
  a[0] += 0.2;  // the trajectory starts away from the arm: the lead-in must get there
  b[0] += 0.4;
  b[2] -= 0.2;
  const std::shared_ptr<const trajectory::JointTrajectory> traj = trajectory::jointMove(*m, a, b, 0.5);
  ASSERT_TRUE(e->post(engine::EngineCommand::run(engine::trajectoryRun(*m, traj))));
  e->runCycles(20000, true);  // the lead-in finishing does not end the run: the sequence goes on
  e->runCycles(20000, true);
  e->runCycles(300);
  const auto s = test::drain(*e);
  ASSERT_FALSE(s.empty());
  const auto& last = s.back();
  for (int j = 0; j < m->dof(); ++j) EXPECT_NEAR(last.q[static_cast<std::size_t>(j)], b[j], 2e-3) << "joint " << j + 1;
  // No jump: the commanded position never moved more than the joint limits allow in one cycle.
  double worst = 0;  // the largest step of J1's command in one cycle [rad]
  for (std::size_t k = 1; k < s.size(); ++k) worst = std::max(worst, std::abs(s[k].qCmd[0] - s[k - 1].qCmd[0]));
  ASSERT_GT(m->joints[0].limits.velocity, 0);
  EXPECT_LT(worst, m->joints[0].limits.velocity * 3.5e-3 * 1.01);

  const model::RobotModel twolink = model::loadRobot("twolink");
  const std::shared_ptr<const trajectory::JointTrajectory> planar = trajectory::jointMove(twolink, Eigen::VectorXd::Zero(2),
                                                                                          Eigen::VectorXd::Constant(2, 0.1), 0.5);
  try {
    (void)engine::trajectoryRun(*m, planar);
    FAIL() << "a two-joint trajectory was taken for the RV-2F";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has 2 joints"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)engine::trajectoryRun(*m, nullptr), std::invalid_argument);
}

TEST(LiveNmpc, BuildsTheExplorersSweepAndRefusesUnknownNames) {
  const auto m = test::rv2f();
  const Eigen::VectorXd q0 = test::rv2fStart();
  nmpc::LiveNmpcRequest r;
  r.solver = "lm";
  r.horizon = "90ms";
  const nmpc::LiveNmpc live = nmpc::makeLiveNmpc(m, q0, r);
  ASSERT_TRUE(live.motion);
  EXPECT_GT(live.duration, 0.5);
  const auto ref = control::sweepReference(*m, q0, r.speed);
  EXPECT_DOUBLE_EQ(live.duration, ref->endTime() - ref->startTime());
  auto bad = r;
  bad.solver = "newton";
  try {
    (void)nmpc::makeLiveNmpc(m, q0, bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'newton'"), std::string::npos);
  }
  bad = r;
  bad.horizon = "45ms";
  EXPECT_THROW((void)nmpc::makeLiveNmpc(m, q0, bad), std::invalid_argument);
  EXPECT_THROW((void)nmpc::makeLiveNmpc(m, Eigen::VectorXd::Zero(3), r), std::invalid_argument);
}
