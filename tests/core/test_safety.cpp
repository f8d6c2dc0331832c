// SPDX-License-Identifier: Apache-2.0
// Safety between controller and link: across seeded random controller outputs, NaN and
// +-inf included, no command outside the limits ever leaves the filter.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "engine/Safety.hpp"
#include "engine/Status.hpp"
#include "model/RobotLoader.hpp"

using namespace wb;

TEST(Safety, NoCommandOutsideTheLimitsEverLeaves) {
  for (const char* name : {"rv2f", "stanford", "puma560"}) {
    const auto m = model::loadRobot(name);
    const double dt = 3.5e-3;
    engine::SafetyFilter f(engine::SafetyLimits::fromModel(m), dt);
    const auto& L = f.limits();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-10, 10);
    const double special[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                              -std::numeric_limits<double>::infinity(), 1e300, -1e300};
    const int n = m.dof();
    Eigen::VectorXd desired(n), cmd(n), prev(n), prevStep = Eigen::VectorXd::Zero(n);
    f.reset(0.5 * (L.hardMin + L.hardMax));
    prev = f.lastCommand();
    int brakingCycles = 0, accelChecked = 0;
    for (int k = 0; k < 200000; ++k) {
      const int mode = (k / 500) % 4;  // phases: wild jumps, specials, steady drift towards a limit, hold
      for (int i = 0; i < n; ++i) {
        if (mode == 0) desired[i] = u(rng);
        else if (mode == 1) desired[i] = (rng() % 3 == 0) ? special[rng() % 5] : prev[i] + 0.01 * u(rng);
        else if (mode == 2) desired[i] = L.hardMax[i] + 1.0;
        else desired[i] = prev[i];
      }
      const std::uint16_t flags = f.apply(desired, cmd);
      for (int i = 0; i < n; ++i) {
        ASSERT_TRUE(std::isfinite(cmd[i]));
        ASSERT_GE(cmd[i], L.softMin[i]) << name << " joint " << i;
        ASSERT_LE(cmd[i], L.softMax[i]) << name << " joint " << i;
        ASSERT_GE(cmd[i], L.hardMin[i]);
        ASSERT_LE(cmd[i], L.hardMax[i]);
        const double step = cmd[i] - prev[i];
        ASSERT_LE(std::abs(step), L.velocity[i] * dt * (1 + 1e-12)) << name << " joint " << i;
        if (!(flags & engine::kClampPosition)) {
          ++accelChecked;
          ASSERT_LE(std::abs(step - prevStep[i]), L.acceleration[i] * dt * dt * (1 + 1e-9) + 1e-15)
              << name << " joint " << i << " cycle " << k << " flags " << flags << " cmd " << cmd[i] << " prev " << prev[i]
              << " prevStep " << prevStep[i];
        }
        prevStep[i] = step;
      }
      if (flags & engine::kBraking) ++brakingCycles;
      prev = cmd;
    }
    EXPECT_GT(brakingCycles, 100) << "the drift phases reach the limits";
    EXPECT_GT(accelChecked, 100000);
  }
}

TEST(Safety, BrakesToAStopInsideTheSoftLimitAtTheAccelerationLimit) {
  const auto m = model::loadRobot("rv2f");
  const double dt = 3.5e-3;
  engine::SafetyFilter f(engine::SafetyLimits::fromModel(m), dt);
  const auto& L = f.limits();
  Eigen::VectorXd q = m.homeConfiguration(), cmd(m.dof());
  f.reset(q);
  Eigen::VectorXd target = q;
  target[0] = 100;  // far beyond J1's limit: full speed towards it
  double prev = f.lastCommand()[0];
  int positionClamps = 0;
  for (int k = 0; k < 5000; ++k) {
    const auto flags = f.apply(target, cmd);
    positionClamps += (flags & engine::kClampPosition) ? 1 : 0;
    prev = cmd[0];
  }
  EXPECT_NEAR(prev, L.softMax[0], 1e-6);
  EXPECT_EQ(positionClamps, 0) << "braking alone stops it, the last-resort clamp is never needed";
}

TEST(Safety, AnArmStartingAtAHardLimitDoesNotJumpAndMayOnlyMoveBackIn) {
  const auto m = model::loadRobot("rv2f");
  engine::SafetyFilter f(engine::SafetyLimits::fromModel(m), 3.5e-3);
  Eigen::VectorXd q = m.readyPose(), cmd(6);
  q[2] = 0;  // J3 at its lower hard limit, below the soft one
  f.reset(q);
  EXPECT_EQ(f.lastCommand()[2], 0.0);
  Eigen::VectorXd d = q;
  d[2] = -1;  // further out: refused
  f.apply(d, cmd);
  EXPECT_EQ(cmd[2], 0.0);
  d[2] = 1;  // back in: allowed, at the acceleration limit
  f.apply(d, cmd);
  EXPECT_GT(cmd[2], 0.0);
  EXPECT_LE(cmd[2], f.limits().acceleration[2] * 3.5e-3 * 3.5e-3 * (1 + 1e-12));
}

TEST(Safety, NonFiniteOutputIsHeldAndFlagged) {
  const auto m = model::loadRobot("rv2f");
  engine::SafetyFilter f(engine::SafetyLimits::fromModel(m), 3.5e-3);
  const Eigen::VectorXd q0 = (m.homeConfiguration().array() + 0.1).matrix();
  f.reset(q0);
  Eigen::VectorXd d = Eigen::VectorXd::Constant(m.dof(), std::numeric_limits<double>::quiet_NaN()), cmd(m.dof());
  const auto flags = f.apply(d, cmd);
  EXPECT_TRUE(flags & engine::kNonFinite);
  EXPECT_TRUE(cmd.isApprox(f.lastCommand()));
  EXPECT_LT((cmd - q0).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(f.feedbackOutsideLimits(q0), -1);
  Eigen::VectorXd out = q0;
  out[2] = -1;  // J3 below 0
  EXPECT_EQ(f.feedbackOutsideLimits(out), 2);
  out[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(f.feedbackOutsideLimits(out), 2);
}

// Found by the hour-long soak against melfa-sim: at full speed a step of exactly
// velocity x period, sent as 32-bit floats, read up to a float step over the limit and the
// controller refused it (and every target after it). The filter keeps a margin wider than
// that rounding, so even a controller that checks without any tolerance takes every step.
TEST(Safety, FullSpeedStepsStayUnderTheLimitAfterFloatRounding) {
  const auto m = model::loadRobot("rv2f");
  const double dt = 3.5e-3;
  engine::SafetyFilter f(engine::SafetyLimits::fromModel(m), dt);
  const int n = m.dof();
  Eigen::VectorXd q = m.homeConfiguration(), cmd(n);
  f.reset(q);
  Eigen::VectorXd desired = q;
  std::vector<float> previous(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) previous[static_cast<std::size_t>(i)] = static_cast<float>(q[i]);
  int fullSpeedSteps = 0;
  for (int k = 0; k < 4000; ++k) {
    // Far ahead, alternating direction every 1000 cycles: velocity-clamped most of the time.
    for (int i = 0; i < n; ++i) desired[i] = (k / 1000) % 2 == 0 ? m.joints[i].limits.max : m.joints[i].limits.min;
    const auto flags = f.apply(desired, cmd);
    if (flags & engine::kClampVelocity) ++fullSpeedSteps;
    for (int i = 0; i < n; ++i) {
      const float sent = static_cast<float>(cmd[i]);
      const double step = std::abs(static_cast<double>(sent) - static_cast<double>(previous[static_cast<std::size_t>(i)]));
      ASSERT_LE(step, m.joints[i].limits.velocity * dt) << "joint " << i << " cycle " << k;
      previous[static_cast<std::size_t>(i)] = sent;
    }
  }
  EXPECT_GT(fullSpeedSteps, 1000);  // the check ran where it matters
}
