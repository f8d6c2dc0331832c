// SPDX-License-Identifier: Apache-2.0
// End to end over loopback: the engine's MELFA link against melfa-sim, once clean and once
// per fault flag. Each run either follows the move or stops safely with the right reason.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "MelfaSimProcess.hpp"
#include "engine/Engine.hpp"
#include "engine/FollowTrajectory.hpp"
#include "link/ControllerEmulator.hpp"
#include "link/MelfaLink.hpp"
#include "link/MelfaPacket.hpp"
#include "model/RobotLoader.hpp"
#include "trajectory/JointMove.hpp"

using namespace wb;

namespace {

struct Outcome {
  engine::EngineSummary summary;
  double maxTrackingError = 0;
  std::uint64_t sentWhileStopped = 0;  ///< commands that differed from the previous one after a stop
  nlohmann::json sim;
};

std::shared_ptr<const model::RobotModel> rv2f() {
  static auto m = std::make_shared<const model::RobotModel>(model::loadRobot("rv2f"));
  return m;
}

/// A 1.2 rad move of J1 and 0.4 rad of J2 from the ready pose, then 0.2 s of hold.
Outcome runAgainst(const std::vector<std::string>& simArgs, std::function<void(const link::MelfaLink&)> during = {}) {
  test::MelfaSimProcess sim(simArgs);
  EXPECT_GT(sim.port(), 0) << "melfa-sim did not start";
  link::MelfaLinkConfig c;
  c.controller = {0x7F000001u, static_cast<std::uint16_t>(sim.port())};
  c.period = 3.5e-3;
  c.lostAfter = 100;
  auto linkPtr = std::make_unique<link::MelfaLink>(c);
  const link::MelfaLink* raw = linkPtr.get();
  engine::EngineConfig cfg;
  cfg.realtime = false;
  engine::Engine e(rv2f(), std::move(linkPtr), cfg);
  std::string err;
  Outcome o;
  if (!e.open(err)) {
    ADD_FAILURE() << err;
    return o;
  }
  engine::ArmState a;
  e.armState().read(a);
  const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(a.q.data(), 6);
  Eigen::VectorXd q1 = q0;
  q1[0] += 1.2;
  q1[1] += 0.4;
  e.post(engine::EngineCommand::run(std::make_shared<engine::FollowTrajectory>(
      std::shared_ptr<const trajectory::JointTrajectory>(trajectory::jointMove(*rv2f(), q0, q1, 0.5)), 0.01)));
  std::thread side;
  if (during) side = std::thread([&] { during(*raw); });
  e.runCycles(600);  // 2.1 s: the move takes ~0.9 s
  if (side.joinable()) side.join();
  engine::CycleSample s, prev;
  bool havePrev = false;
  while (e.samples().tryPop(s)) {
    if (s.stop == engine::StopReason::None && (s.flags & engine::kFeedbackOk))
      for (int i = 0; i < 6; ++i) o.maxTrackingError = std::max(o.maxTrackingError, std::abs(s.qRef[i] - s.q[i]));
    if (havePrev && s.stop != engine::StopReason::None && s.qCmd != prev.qCmd) ++o.sentWhileStopped;
    prev = s;
    havePrev = true;
  }
  e.stop();
  o.summary = e.summary();
  o.sim = sim.stop();
  return o;
}

void expectCompleted(const Outcome& o) {
  EXPECT_EQ(o.summary.stop, engine::StopReason::None) << engine::stopReasonText(o.summary.stop);
  EXPECT_FALSE(o.summary.linkLost);
  EXPECT_EQ(o.summary.motionsFinished, 1u);
  EXPECT_LT(o.maxTrackingError, 0.15);
  EXPECT_EQ(o.sim.value("rejected", -1), 0) << "melfa-sim never saw a bad target";
}

}  // namespace

TEST(MelfaLoopback, CleanRunFollowsTheMove) {
  const Outcome o = runAgainst({});
  expectCompleted(o);
  // No loss is injected; a reply may still miss its cycle when the machine is busy (CI runs
  // tests in parallel), so allow 1 % without asserting on timing.
  EXPECT_LE(o.summary.link.timeouts, 6u);
  EXPECT_EQ(o.summary.link.malformed, 0u);
  EXPECT_GE(o.sim.value("requests", 0), 600);
}

TEST(MelfaLoopback, RandomLossIsRiddenThrough) {
  const Outcome o = runAgainst({"--loss", "0.05", "--seed", "3"});
  expectCompleted(o);
  EXPECT_GT(o.summary.link.timeouts, 5u);
  EXPECT_GT(o.sim.value("dropped", 0), 5);
}

TEST(MelfaLoopback, ShortBurstIsRiddenThrough) {
  const Outcome o = runAgainst({"--burst-loss", "10", "--burst-at", "100"});
  expectCompleted(o);
  EXPECT_GE(o.summary.link.timeouts, 10u);
}

TEST(MelfaLoopback, LongBurstTripsTheWatchdog) {
  const Outcome o = runAgainst({"--burst-loss", "40", "--burst-at", "100"});
  EXPECT_EQ(o.summary.stop, engine::StopReason::Watchdog);
  EXPECT_FALSE(o.summary.linkLost) << "40 < lost-after 100: the link recovers, the engine stays stopped";
  EXPECT_EQ(o.sentWhileStopped, 0u);
}

TEST(MelfaLoopback, ControllerGoingAwayIsDeclaredLost) {
  const Outcome o = runAgainst({"--stop-after", "150"});
  EXPECT_EQ(o.summary.stop, engine::StopReason::Watchdog);
  EXPECT_TRUE(o.summary.linkLost);
  EXPECT_LT(o.summary.cycles, 600u) << "the run ends when the link is lost";
  EXPECT_EQ(o.sentWhileStopped, 0u);
}

TEST(MelfaLoopback, DelayWithinThePeriodIsFine) {
  const Outcome o = runAgainst({"--delay-ms", "1"});
  expectCompleted(o);
  EXPECT_GT(o.sim.value("delayed", 0), 500);
}

TEST(MelfaLoopback, JitteryRepliesAreRiddenThrough) {
  const Outcome o = runAgainst({"--jitter-ms", "2", "--seed", "5"});
  expectCompleted(o);
}

TEST(MelfaLoopback, CorruptedRepliesAreDroppedNeverActedOn) {
  const Outcome o = runAgainst({"--corrupt", "0.1", "--seed", "9"});
  expectCompleted(o);
  EXPECT_GT(o.summary.link.malformed + o.summary.implausibleFeedback, 20u);
  EXPECT_GT(o.summary.implausibleFeedback, 0u) << "joint jumps decode but are caught";
  EXPECT_GT(o.sim.value("corrupted", 0), 30);
}

TEST(MelfaLoopback, DuplicatedRepliesAreDroppedAsStale) {
  const Outcome o = runAgainst({"--duplicate", "0.2", "--seed", "2"});
  expectCompleted(o);
  EXPECT_GT(o.summary.link.stale, 30u);
}

TEST(MelfaLoopback, ReorderedRepliesAreDroppedAsStale) {
  const Outcome o = runAgainst({"--reorder", "0.1", "--seed", "4"});
  expectCompleted(o);
  EXPECT_GT(o.summary.link.stale, 10u);
}

TEST(MelfaLoopback, PacketsFromOtherPeersAreIgnoredAndCounted) {
  std::atomic<int> sent{0};
  const Outcome o = runAgainst({}, [&](const link::MelfaLink& l) {
    link::UdpSocket intruder;
    std::string err;
    if (!intruder.open({0x7F000001u, 0}, err)) return;
    link::MelfaPacket p;
    p.command = link::melfa::kNull;
    p.sendType = link::melfa::kJoint;
    for (int i = 0; i < 6; ++i) p.dat.setJoint(i, 3.0f);  // a far-away "position"
    p.cCount = 0x7FFFFFFF;
    std::uint8_t b[196];
    link::encode(p, b);
    for (int k = 0; k < 50; ++k) {
      intruder.sendTo(l.localAddress(), b, sizeof b);
      ++sent;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  expectCompleted(o);
  EXPECT_EQ(o.summary.link.foreign, static_cast<std::uint64_t>(sent.load()));
}

// melfa-sim refuses what the real controller refuses and says why in `reserve`.
TEST(MelfaLoopback, SimulatorRejectsBadTargetsAndMalformedPackets) {
  test::MelfaSimProcess sim({});
  ASSERT_GT(sim.port(), 0);
  link::UdpSocket s;
  std::string err;
  ASSERT_TRUE(s.open({0x7F000001u, 0}, err)) << err;
  const link::UdpAddress to{0x7F000001u, static_cast<std::uint16_t>(sim.port())};
  auto exchange = [&](const std::vector<std::uint8_t>& bytes, link::MelfaPacket& reply) {
    EXPECT_TRUE(s.sendTo(to, bytes.data(), bytes.size()));
    std::uint8_t buf[512];
    link::UdpAddress from;
    const long n = s.receiveFrom(buf, sizeof buf, from, 1000000000);
    EXPECT_EQ(n, 196);
    return n == 196 && link::decode(buf, 196, reply) == link::DecodeStatus::Ok;
  };
  auto packet = [](std::uint16_t cmd, const Eigen::VectorXd& q, std::uint32_t cc) {
    link::MelfaPacket p;
    p.command = cmd;
    p.sendType = cmd == link::melfa::kMove ? link::melfa::kJoint : link::melfa::kNone;
    p.recvType = link::melfa::kJoint;
    for (int i = 0; i < q.size(); ++i) p.dat.setJoint(i, static_cast<float>(q[i]));
    p.cCount = cc;
    std::vector<std::uint8_t> b(196);
    link::encode(p, b.data());
    return b;
  };
  link::MelfaPacket r;
  const Eigen::VectorXd ready = rv2f()->readyPose();
  ASSERT_TRUE(exchange(packet(link::melfa::kNull, ready, 1), r));
  EXPECT_EQ(r.reserve, link::kTargetAccepted);
  EXPECT_NEAR(r.dat.joint(2), ready[2], 1e-6);
  Eigen::VectorXd q = ready;
  q[0] += 0.5;  // 0.5 rad in one 3.5 ms cycle: 143 rad/s
  ASSERT_TRUE(exchange(packet(link::melfa::kMove, q, 2), r));
  EXPECT_EQ(r.reserve, link::kTargetStepTooLarge);
  q = ready;
  q[2] = -0.1;  // J3 below 0
  ASSERT_TRUE(exchange(packet(link::melfa::kMove, q, 3), r));
  EXPECT_EQ(r.reserve, link::kTargetOutsideLimits);
  q = ready;
  q[0] += 0.01;  // fine
  ASSERT_TRUE(exchange(packet(link::melfa::kMove, q, 4), r));
  EXPECT_EQ(r.reserve, link::kTargetAccepted);
  EXPECT_EQ(r.cCount, 4u);
  std::vector<std::uint8_t> junk(50, 0xEE);
  ASSERT_TRUE(exchange(junk, r));
  EXPECT_EQ(r.reserve, link::kPacketMalformed);
  const auto counters = sim.stop();
  EXPECT_EQ(counters.value("rejected", 0), 3);
  EXPECT_EQ(counters.value("malformed", 0), 1);
}

// The servo and I/O monitor end to end: the engine's MELFA link asks melfa-sim for three
// monitor types every cycle during a move, and writes outputs once with read-back.
TEST(MelfaLoopback, MonitorSlotsAndOutputsEndToEnd) {
  test::MelfaSimProcess sim({"--filter-ms", "10"});
  ASSERT_GT(sim.port(), 0);
  link::MelfaLinkConfig c;
  c.controller = {0x7F000001u, static_cast<std::uint16_t>(sim.port())};
  c.monitor = {link::melfa::kFbJoint, link::melfa::kFJoint, link::melfa::kCmdCurrent};
  engine::EngineConfig cfg;
  cfg.realtime = false;
  engine::Engine e(rv2f(), std::make_unique<link::MelfaLink>(c), cfg);
  std::string err;
  ASSERT_TRUE(e.open(err)) << err;
  engine::ArmState a;
  e.armState().read(a);
  const Eigen::VectorXd q0 = Eigen::Map<const Eigen::VectorXd>(a.q.data(), 6);
  Eigen::VectorXd q1 = q0;
  q1[0] += 0.5;
  e.post(engine::EngineCommand::run(std::make_shared<engine::FollowTrajectory>(
      std::shared_ptr<const trajectory::JointTrajectory>(trajectory::jointMove(*rv2f(), q0, q1, 0.5)), 0.01)));
  e.post(engine::EngineCommand::writeOutputs({0, 0x0003, 0x0002, 5}));
  e.runCycles(100);
  e.post(engine::EngineCommand::ioWindow(16));
  e.post(engine::EngineCommand::setMonitor({link::melfa::kFbPulse, link::melfa::kFbCurrent, link::melfa::kFbPose}));
  e.runCycles(100);
  engine::CycleSample s, last;
  int withJoint = 0, filteredLags = 0, currents = 0, pulses = 0;
  while (e.samples().tryPop(s)) {
    if (!(s.flags & engine::kFeedbackOk)) continue;
    const auto& m = s.monitor;
    if (m[0].type == link::melfa::kFbJoint) {
      ++withJoint;
      for (int i = 0; i < 6; ++i) EXPECT_NEAR(m[0].v[static_cast<std::size_t>(i)], s.q[static_cast<std::size_t>(i)], 1e-6);
      // While J1 moves, the filtered command trails the command the engine sent.
      if (m[1].type == link::melfa::kFJoint && std::abs(m[1].v[0] - s.qCmd[0]) > 1e-4) ++filteredLags;
      if (m[2].type == link::melfa::kCmdCurrent && m[2].v[1] != 0) ++currents;
    } else if (m[0].type == link::melfa::kFbPulse) {
      ++pulses;
      EXPECT_NEAR(m[0].v[0], s.q[0] * 67108864.0 / (2 * M_PI), 8) << "pulses of float joints";
      EXPECT_EQ(m[2].type, link::melfa::kFbPose);
    }
    last = s;
  }
  EXPECT_GT(withJoint, 90);
  EXPECT_GT(filteredLags, 50);
  EXPECT_GT(currents, 90) << "J2 carries the arm's weight";
  EXPECT_GT(pulses, 80);
  EXPECT_EQ(last.io.writeId, 5u);
  EXPECT_EQ(last.io.write, link::IoWriteState::Confirmed);
  EXPECT_EQ(last.io.window, 16);
  EXPECT_TRUE(last.io.inputsValid);
  EXPECT_EQ(last.io.inputs & 0x0003, 0x0002) << "output 1 looped back on input 17";
  e.stop();
  EXPECT_EQ(e.summary().stop, engine::StopReason::None);
}
