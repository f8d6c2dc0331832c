// SPDX-License-Identifier: Apache-2.0
// The servo and I/O monitor of the MELFA link: the slot codec for every data type, the I/O
// schedule against the emulated controller's I/O bank (write once, confirm by read-back,
// loop-back inputs), the emulated monitor values against independent computations, and the
// whole path through the engine on the simulated link.
#include <gtest/gtest.h>

#include <cmath>

#include "TestRobots.hpp"
#include "engine/Engine.hpp"
#include "dynamics/NewtonEuler.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "link/ControllerEmulator.hpp"
#include "link/IoBank.hpp"
#include "link/Monitor.hpp"
#include "link/SimulatedLink.hpp"
#include "math/Rotation.hpp"
#include "model/RobotLoader.hpp"

using namespace wb;
using namespace wb::link;

namespace {

const model::RobotModel& rv2f() {
  static const model::RobotModel m = model::loadRobot("rv2f");
  return m;
}

TEST(MonitorCodec, EverySlotTypeSurvivesThePacket) {
  for (std::uint16_t t = melfa::kNone; t <= melfa::kFbCurrent; ++t) {
    MelfaPacket p;
    std::array<double, 8> v{};
    for (int i = 0; i < 8; ++i)
      v[static_cast<std::size_t>(i)] = (i % 2 ? -1 : 1) *
                                       (0.25 * i + (melfa::layoutOf(t) == melfa::Layout::Pulse ? 1234567 : 0.5));
    const int slot = t % 3;
    p.monitor[static_cast<std::size_t>(slot)].type = t;
    writeSlot(t, v, p.monitor[static_cast<std::size_t>(slot)].dat);
    std::uint8_t bytes[melfa::kPacketSize];
    encode(p, bytes);
    MelfaPacket q;
    ASSERT_EQ(decode(bytes, sizeof bytes, q), DecodeStatus::Ok) << melfa::dataTypeName(t);
    ASSERT_EQ(q.monitor[static_cast<std::size_t>(slot)].type, t);
    std::array<double, 8> back;
    readSlot(t, q.monitor[static_cast<std::size_t>(slot)].dat, back);
    for (int i = 0; i < 8; ++i) {
      const double want = melfa::layoutOf(t) == melfa::Layout::None    ? 0
                          : melfa::layoutOf(t) == melfa::Layout::Pulse ? std::round(v[static_cast<std::size_t>(i)])
                                                                       : static_cast<float>(v[static_cast<std::size_t>(i)]);
      EXPECT_EQ(back[static_cast<std::size_t>(i)], want) << melfa::dataTypeName(t) << " value " << i;
    }
  }
}

TEST(MonitorCodec, PulsesSaturateInsteadOfWrapping) {
  MelfaData d;
  std::array<double, 8> v{};
  v[0] = 1e12;
  v[1] = -1e12;
  v[2] = std::nan("");
  writeSlot(melfa::kFbPulse, v, d);
  EXPECT_EQ(d.pulse(0), 2147483647);
  EXPECT_EQ(d.pulse(1), -2147483647 - 1);
  EXPECT_EQ(d.pulse(2), 0);
}

TEST(MonitorCodec, TypesByNameAndUnits) {
  std::uint16_t t = 0;
  EXPECT_TRUE(parseMonitorType("cmdcur", t));
  EXPECT_EQ(t, melfa::kCmdCurrent);
  EXPECT_TRUE(parseMonitorType("FB_PULSE", t));
  EXPECT_EQ(t, melfa::kFbPulse);
  EXPECT_TRUE(parseMonitorType("5", t));
  EXPECT_EQ(t, melfa::kFJoint);
  EXPECT_FALSE(parseMonitorType("12", t));
  EXPECT_FALSE(parseMonitorType("current", t));
  EXPECT_FALSE(parseMonitorType("", t));
  EXPECT_STREQ(monitorUnit(melfa::kFbCurrent), "%");
  EXPECT_STREQ(monitorUnit(melfa::kFJoint), "rad");
  EXPECT_STREQ(monitorUnit(melfa::kFbPose), "mm, rad");
  EXPECT_STREQ(monitorUnit(melfa::kPulse), "pulse");
}

/// One exchange between the PC's schedule and the controller's bank, through the packet bytes.
void exchange(IoSchedule& pc, IoBank& bank, double t) {
  MelfaPacket req, rep;
  pc.fill(req);
  std::uint8_t b[melfa::kPacketSize];
  encode(req, b);
  MelfaPacket onWire;
  ASSERT_EQ(decode(b, sizeof b, onWire), DecodeStatus::Ok);
  bank.answer(onWire, rep, t);
  encode(rep, b);
  MelfaPacket back;
  ASSERT_EQ(decode(b, sizeof b, back), DecodeStatus::Ok);
  pc.take(back);
}

TEST(IoMonitor, ReadsInputsAndOutputsAlternately) {
  IoSchedule pc;
  IoBank bank;
  for (int k = 0; k < 4; ++k) exchange(pc, bank, 0.5);
  ASSERT_TRUE(pc.state().inputsValid);
  ASSERT_TRUE(pc.state().outputsValid);
  EXPECT_EQ(pc.state().inputs, 0x000B);  // servo on, operation enabled, door closed; no part at t = 0.5 s
  EXPECT_EQ(pc.state().outputs, 0);
  for (int k = 0; k < 2; ++k) exchange(pc, bank, 2.5);
  EXPECT_EQ(pc.state().inputs, 0x000F) << "the part-present input toggles every 2 s";
  // Another window: its bits, and stale values are not kept.
  pc.setWindow(16);
  EXPECT_FALSE(pc.state().inputsValid);
  exchange(pc, bank, 2.5);
  exchange(pc, bank, 2.5);
  EXPECT_TRUE(pc.state().inputsValid);
  EXPECT_EQ(pc.state().inputs, 0);
}

TEST(IoMonitor, AWriteGoesOutOnceAndIsConfirmedByReadBack) {
  IoSchedule pc;
  IoBank bank;
  exchange(pc, bank, 0);
  ASSERT_TRUE(pc.requestWrite({0, 0x0005, 0x0005, 1}));
  EXPECT_EQ(pc.state().write, IoWriteState::Pending);
  EXPECT_FALSE(pc.requestWrite({0, 0x0002, 0x0002, 2})) << "a second write while the first is unconfirmed";
  exchange(pc, bank, 0);
  EXPECT_EQ(pc.state().write, IoWriteState::Confirmed);
  EXPECT_EQ(pc.state().writeId, 1u);
  for (int k = 0; k < 50; ++k) exchange(pc, bank, 0);
  EXPECT_EQ(bank.writes(), 1u) << "the write is sent exactly once";
  EXPECT_EQ(bank.read(true, 0), 0x0005);
  // Only the masked bits change.
  ASSERT_TRUE(pc.requestWrite({0, 0x0006, 0x0002, 3}));
  exchange(pc, bank, 0);
  EXPECT_EQ(pc.state().write, IoWriteState::Confirmed);
  EXPECT_EQ(bank.read(true, 0), 0x0003);
  // The outputs come back on the loop-back inputs 16..31.
  pc.setWindow(16);
  for (int k = 0; k < 2; ++k) exchange(pc, bank, 0);
  EXPECT_EQ(pc.state().inputs, 0x0003);
  EXPECT_FALSE(pc.requestWrite({0, 1, 1, 0})) << "id 0 is not a write";
}

TEST(IoMonitor, AWriteOutsideTheBankIsReportedNotConfirmed) {
  IoSchedule pc;
  IoBank bank;
  ASSERT_TRUE(pc.requestWrite({IoBank::kBits, 0xFFFF, 0xFFFF, 7}));
  for (int k = 0; k < IoSchedule::kConfirmCycles + 2; ++k) exchange(pc, bank, 0);
  EXPECT_EQ(pc.state().write, IoWriteState::NotConfirmed);
  EXPECT_EQ(bank.writes(), 0u);
  EXPECT_TRUE(pc.requestWrite({0, 1, 1, 8})) << "a new write may follow a failed one";
  // Replies that never come end the wait as well (counted per exchange sent).
  MelfaPacket p;
  for (int k = 0; k < IoSchedule::kConfirmCycles + 2; ++k) pc.fill(p);
  EXPECT_EQ(pc.state().write, IoWriteState::NotConfirmed);
  EXPECT_EQ(pc.state().writeId, 8u);
}

TEST(EmulatedMonitor, ValuesMatchIndependentComputations) {
  const auto& m = rv2f();
  const double dt = 3.5e-3;
  ControllerEmulator emu(m, dt);
  emu.setCommandFilter(10e-3);
  Eigen::VectorXd q0 = m.readyPose();
  emu.reset(q0);
  Joints target{};
  for (int i = 0; i < 6; ++i) target[static_cast<std::size_t>(i)] = q0[i];
  target[0] += 0.01;  // a step J1 may take in one period
  ASSERT_EQ(emu.setTarget(target), kTargetAccepted);
  emu.advance();
  std::array<double, 8> v;
  // FJOINT: one period of a first-order lag with 10 ms.
  emu.monitorValues(melfa::kFJoint, v);
  EXPECT_NEAR(v[0], q0[0] + 0.01 * (1 - std::exp(-dt / 10e-3)), 1e-12);
  EXPECT_NEAR(v[1], q0[1], 1e-12);
  emu.monitorValues(melfa::kJoint, v);
  EXPECT_DOUBLE_EQ(v[0], target[0]);
  // FB_JOINT and FB_PULSE: the measured arm, and it in pulses of 2^26 per turn (no encoder data).
  emu.monitorValues(melfa::kFbJoint, v);
  const auto q = emu.q();
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(v[static_cast<std::size_t>(i)], q[i]);
  emu.monitorValues(melfa::kFbPulse, v);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(v[static_cast<std::size_t>(i)], q[i] * 67108864.0 / (2 * M_PI), 0.5);
  // FB_POSE: the tool pose in mm and roll-pitch-yaw.
  emu.monitorValues(melfa::kFbPose, v);
  const math::Transform T = kinematics::toolPose(m, Eigen::VectorXd(q));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(v[static_cast<std::size_t>(k)], T.p[k] * 1e3, 1e-9);
  const Eigen::Vector3d rpy = math::rotationToRpy(T.R);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(v[static_cast<std::size_t>(3 + k)], rpy[k], 1e-12);
  // Currents: J1 accelerates positive, so its current is positive, and the delivered one
  // differs from the commanded while it lags; J2 holds the arm against gravity.
  std::array<double, 8> cmd, fb;
  emu.monitorValues(melfa::kCmdCurrent, cmd);
  emu.monitorValues(melfa::kFbCurrent, fb);
  EXPECT_GT(cmd[0], 0);
  EXPECT_GT(fb[0], 0);
  EXPECT_NE(fb[0], cmd[0]);
  EXPECT_NE(cmd[1], 0) << "gravity load on J2";
  for (int i = 0; i < 6; ++i) EXPECT_LE(std::abs(cmd[static_cast<std::size_t>(i)]), 200);
  // Held for a second, the current loop has caught up and J1 needs no torque.
  for (int k = 0; k < 300; ++k) emu.advance();
  emu.monitorValues(melfa::kCmdCurrent, cmd);
  emu.monitorValues(melfa::kFbCurrent, fb);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(fb[static_cast<std::size_t>(i)], cmd[static_cast<std::size_t>(i)]) << "axis " << i + 1;
  EXPECT_EQ(cmd[0], 0);
  // The gravity share of J2's current matches g(q) over the rating.
  Eigen::VectorXd g(6);
  dynamics::DynamicsWorkspace ws(m);
  dynamics::gravityTorque(m, Eigen::VectorXd(emu.q()), ws, g);
  EXPECT_NEAR(cmd[1], 100 * g[1] / emu.ratedTorque()[1], 0.5 + 1e-9);
}

TEST(EmulatedMonitor, PulsesFollowTheEncoderAndGearRatioOfTheRobotFile) {
  model::RobotModel m = model::loadRobot("twolink");
  m.joints[0].encoder = model::Encoder{4096};
  model::Motor mo;
  mo.gearRatio = 50;
  m.joints[0].motor = mo;
  m.compile();
  ControllerEmulator emu(m, 1e-3);
  Eigen::VectorXd q(2);
  q << 0.3, -0.2;
  emu.reset(q);
  std::array<double, 8> v;
  emu.monitorValues(melfa::kFbPulse, v);
  EXPECT_NEAR(v[0], std::round(0.3 * 4096 * 50 / (2 * M_PI)), 0.5);
  EXPECT_NEAR(v[1], std::round(-0.2 * 67108864.0 / (2 * M_PI)), 0.5);
}

TEST(EngineMonitor, SamplesCarryTheSlotsAndAConfirmedWrite) {
  auto m = std::make_shared<const model::RobotModel>(rv2f());
  engine::EngineConfig cfg;
  cfg.virtualTime = true;
  cfg.realtime = false;
  engine::Engine e(m, std::make_unique<SimulatedLink>(*m, 3.5e-3), cfg);
  std::string err;
  ASSERT_TRUE(e.open(err)) << err;
  ASSERT_TRUE(e.post(engine::EngineCommand::setMonitor({melfa::kFbJoint, melfa::kFbPulse, melfa::kFbCurrent})));
  ASSERT_TRUE(e.post(engine::EngineCommand::writeOutputs({0, 0x00F0, 0x0050, 42})));
  e.runCycles(10);
  ASSERT_TRUE(e.post(engine::EngineCommand::ioWindow(16)));
  e.runCycles(10);
  engine::CycleSample s, last;
  int n = 0;
  while (e.samples().tryPop(s)) last = s, ++n;
  ASSERT_EQ(n, 20);
  EXPECT_EQ(last.monitor[0].type, melfa::kFbJoint);
  EXPECT_EQ(last.monitor[1].type, melfa::kFbPulse);
  EXPECT_EQ(last.monitor[2].type, melfa::kFbCurrent);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(last.monitor[0].v[static_cast<std::size_t>(i)], last.q[static_cast<std::size_t>(i)], 1e-6);  // floats on the wire
    EXPECT_NEAR(last.monitor[1].v[static_cast<std::size_t>(i)], last.q[static_cast<std::size_t>(i)] * 67108864.0 / (2 * M_PI),
                0.5);
  }
  EXPECT_EQ(last.io.writeId, 42u);
  EXPECT_EQ(last.io.write, IoWriteState::Confirmed);
  EXPECT_EQ(last.io.window, 16);
  EXPECT_TRUE(last.io.inputsValid);
  EXPECT_EQ(last.io.inputs, 0x0050) << "outputs 4 and 6 seen on the loop-back inputs 20 and 22";
  e.stop();
}

}  // namespace

// The emulator refuses a step beyond velocity x period, but not one that reads over the
// limit only through the 32-bit floats the targets travel in.
TEST(EmulatedController, AFullSpeedStreamInFloatsIsTakenAndAFasterOneIsNot) {
  const auto& m = rv2f();
  const double dt = 3.5e-3;
  for (const double share : {1.0, 1.01}) {
    ControllerEmulator emu(m, dt);
    Eigen::VectorXd q = m.readyPose();
    emu.reset(q);
    int refused = 0;
    double exact = q[2];
    for (int k = 1; k <= 2000; ++k) {
      exact -= share * m.joints[2].limits.velocity * dt * ((k / 20) % 2 == 0 ? 1 : -1);
      Joints target{};
      for (int i = 0; i < 6; ++i) target[static_cast<std::size_t>(i)] = static_cast<float>(i == 2 ? exact : q[i]);
      if (emu.setTarget(target) != kTargetAccepted) ++refused;
      emu.advance();
    }
    if (share == 1.0) EXPECT_EQ(refused, 0);
    else EXPECT_GT(refused, 0);
  }
}
