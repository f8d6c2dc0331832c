// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include "model/RobotLoader.hpp"
#include "trajectory/JointMove.hpp"
#include "trajectory/Knots.hpp"

using namespace wb;

TEST(JointMove, StaysWithinTheScaledLimits) {
  const auto m = model::loadRobot("rv2f");
  Eigen::VectorXd a(6), b(6), q(6), qd(6), qdd(6);
  a << 0, 0, 0.5, 0, 0, 0;
  b << 2, -1, 2.5, 3, 1.5, -6;
  const auto tr = trajectory::jointMove(m, a, b, 0.5);
  double peakV = 0, peakA = 0;
  for (int k = 0; k <= 2000; ++k) {
    tr->evaluate(tr->endTime() * k / 2000.0, q, qd, qdd);
    for (int i = 0; i < 6; ++i) {
      peakV = std::max(peakV, std::abs(qd[i]) / m.joints[i].limits.velocity);
      peakA = std::max(peakA, std::abs(qdd[i]) / m.joints[i].limits.acceleration);
    }
  }
  EXPECT_LE(peakV, 0.5 + 1e-3);
  EXPECT_LE(peakA, 0.5 + 1e-3);
  EXPECT_GT(std::max(peakV, peakA), 0.49) << "and uses them";
  tr->evaluate(tr->endTime(), q, qd, qdd);
  EXPECT_LT((q - b).norm(), 1e-12);
  EXPECT_LT(qd.norm(), 1e-12);
}

TEST(JointMove, RejectsTargetsOutsideTheLimits) {
  const auto m = model::loadRobot("rv2f");
  Eigen::VectorXd a = Eigen::VectorXd::Zero(6), b = a;
  b[2] = -0.5;
  try {
    trajectory::jointMove(m, a, b);
    FAIL();
  } catch (const trajectory::TrajectoryError& e) {
    EXPECT_NE(std::string(e.what()).find("J3"), std::string::npos) << e.what();
  }
}

TEST(JointPath, ParsesAndRejectsClearly) {
  const auto m = model::loadRobot("twolink");
  const auto ok = trajectory::parseJointPath(
      R"({"format":"wb-joint-path/1","angle_unit":"deg","method":"ptp5","points":[{"t":0,"q":[0,0]},{"t":1,"q":[90,45]}]})",
      "p.json", m);
  Eigen::VectorXd q(2), qd(2), qdd(2);
  ok->evaluate(1, q, qd, qdd);
  EXPECT_NEAR(q[0], M_PI / 2, 1e-12);
  auto expectError = [&](const std::string& text, const std::string& needle) {
    try {
      (void)trajectory::parseJointPath(text, "p.json", m);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const trajectory::TrajectoryError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("p.json: ", 0), 0u);
    }
  };
  expectError("{", "not valid JSON");
  expectError(R"({"format":"x","points":[]})", "$.format");
  expectError(R"({"format":"wb-joint-path/1","points":[{"t":0,"q":[0]},{"t":1,"q":[0,0]}]})", "$.points[0].q");
  expectError(R"({"format":"wb-joint-path/1","points":[{"t":0,"q":[0,0]},{"t":0,"q":[0,0]}]})", "times must increase");
  expectError(R"({"format":"wb-joint-path/1","method":"magic","points":[{"t":0,"q":[0,0]},{"t":1,"q":[0,0]}]})", "$.method");
  expectError(R"({"format":"wb-joint-path/1","points":[{"t":0,"q":[0,0]},{"t":1,"q":[99,0]}]})", "outside the limits");
  expectError(R"({"format":"wb-joint-path/1","extra":1,"points":[]})", "$.extra");
}
