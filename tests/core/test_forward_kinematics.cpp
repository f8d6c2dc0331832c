// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <nlohmann/json.hpp>

#include "TestRobots.hpp"
#include "kinematics/ForwardKinematics.hpp"

using namespace wb;
using nlohmann::json;

namespace {

// Independent reference: the textbook product of 4x4 standard DH matrices.
Eigen::Matrix4d dhMatrix(double theta, double d, double a, double alpha) {
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha), sa = std::sin(alpha);
  Eigen::Matrix4d A;
  A << ct, -st * ca, st * sa, a * ct, st, ct * ca, -ct * sa, a * st, 0, sa, ca, d, 0, 0, 0, 1;
  return A;
}

struct DhRow {
  double theta, d, a, alpha;
  bool prismatic;
};

// The same chain written in the three conventions the loader reads.
json chainAs(const std::vector<DhRow>& rows, const std::string& conv) {
  json joints = json::array();
  const std::size_t n = rows.size();
  for (std::size_t i = 0; i < n; ++i) {
    const DhRow& r = rows[i];
    json j{{"name", "J" + std::to_string(i + 1)},
           {"type", r.prismatic ? "prismatic" : "revolute"},
           {"limits", {{"position", {-3, 3}}}}};
    if (conv == "dh") {
      j.update({{"theta", r.theta}, {"d", r.d}, {"a", r.a}, {"alpha", r.alpha}});
    } else if (conv == "mdh") {  // Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)
      const double aPrev = i ? rows[i - 1].a : 0, alphaPrev = i ? rows[i - 1].alpha : 0;
      j.update({{"theta", r.theta}, {"d", r.d}, {"a", aPrev}, {"alpha", alphaPrev}});
    } else {  // axis offset (revolute rows): the previous row's Tz(d) Tx(a) Rx(alpha), then Rz(q + theta)
      const double dPrev = i ? rows[i - 1].d : 0, aPrev = i ? rows[i - 1].a : 0, alphaPrev = i ? rows[i - 1].alpha : 0;
      j.update({{"xyz", {aPrev, 0, dPrev}}, {"rpy", {alphaPrev, 0, 0}}, {"axis", "z"}, {"offset", r.theta}});
    }
    joints.push_back(j);
  }
  json doc{{"name", "chain_" + conv}, {"convention", conv}, {"joints", joints}};
  const DhRow& last = rows.back();
  if (conv == "mdh") doc["tool"] = {{"xyz", {last.a, 0, 0}}, {"rpy", {last.alpha, 0, 0}}};
  if (conv == "axis_offset") doc["tool"] = {{"xyz", {last.a, 0, last.d}}, {"rpy", {last.alpha, 0, 0}}};
  return doc;
}

}  // namespace

TEST(ForwardKinematics, Puma560FlangeAtZeroIsThePublishedValue) {
  const model::RobotModel m = model::loadRobot("puma560");
  const math::Transform T = kinematics::toolPose(m, Eigen::VectorXd::Zero(6));
  EXPECT_NEAR(T.p.x(), 0.4521, 1e-12);
  EXPECT_NEAR(T.p.y(), -0.15005, 1e-12);
  EXPECT_NEAR(T.p.z(), 0.4318, 1e-12);
}

TEST(ForwardKinematics, Rv2fZeroPoseMatchesTheDataSheet) {
  const model::RobotModel m = model::loadRobot("rv2f");
  kinematics::KinematicsWorkspace ws(m);
  kinematics::forwardKinematics(m, Eigen::VectorXd::Zero(6), ws);
  EXPECT_NEAR(ws.axisPoint[1].z(), 0.295, 1e-12);                         // J2 axis 295 mm above the base
  EXPECT_NEAR((ws.axisPoint[2] - ws.axisPoint[1]).norm(), 0.230, 1e-12);  // upper arm
  // Elbow offset 50 mm and forearm 270 mm from J3 to the wrist centre (J5 axis).
  const Eigen::Vector3d elbowToWrist = ws.axisPoint[4] - ws.axisPoint[2];
  EXPECT_NEAR(elbowToWrist.x(), -0.050, 1e-12);
  EXPECT_NEAR(elbowToWrist.z(), 0.270, 1e-12);
  EXPECT_NEAR((ws.flange().p - ws.axisPoint[4]).z(), 0.070, 1e-12);  // wrist to flange
  EXPECT_NEAR(ws.flange().p.y(), 0.0, 1e-12);                        // the y offsets cancel
  // J2 positive tilts the arm forward (+x).
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q[1] = 0.3;
  EXPECT_GT(kinematics::toolPose(m, q, true).p.x(), 0.1);
}

TEST(ForwardKinematics, MatchesIndependentDhProductOnRandomConfigurations) {
  std::mt19937 rng(7);
  for (const char* name : {"puma560", "stanford", "irp6", "twolink"}) {
    const model::RobotModel m = model::loadRobot(name);
    const json doc = json::parse(std::ifstream(m.filePath));
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(m, rng);
      Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
      for (int i = 0; i < m.dof(); ++i) {
        const json& j = doc["joints"][i];
        const double deg = M_PI / 180;
        const double theta = j.value("theta", 0.0) * deg, d = j.value("d", 0.0), a = j.value("a", 0.0);
        const double alpha = j.value("alpha", 0.0) * deg;
        const bool prismatic = j.value("type", "revolute") == "prismatic";
        T = T * (prismatic ? dhMatrix(theta, d + q[i], a, alpha) : dhMatrix(theta + q[i], d, a, alpha));
      }
      const math::Transform got = kinematics::toolPose(m, q);
      EXPECT_LT((got.matrix() - T).cwiseAbs().maxCoeff(), 1e-12) << name << " trial " << trial;
    }
  }
}

TEST(ForwardKinematics, ThreeConventionsDescribeTheSameChain) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int chain = 0; chain < 10; ++chain) {
    std::vector<DhRow> rows;
    for (int i = 0; i < 5; ++i) rows.push_back({u(rng), u(rng) * 0.3, u(rng) * 0.3, u(rng), i == 2});
    const model::RobotModel dh = model::loadRobotFromString(chainAs(rows, "dh").dump(), "dh");
    const model::RobotModel mdh = model::loadRobotFromString(chainAs(rows, "mdh").dump(), "mdh");
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q(5);
      for (int i = 0; i < 5; ++i) q[i] = u(rng);
      const Eigen::Matrix4d a = kinematics::toolPose(dh, q).matrix();
      EXPECT_LT((kinematics::toolPose(mdh, q).matrix() - a).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
  // Axis-offset form of an all-revolute chain.
  for (int chain = 0; chain < 10; ++chain) {
    std::vector<DhRow> rows;
    for (int i = 0; i < 6; ++i) rows.push_back({u(rng), u(rng) * 0.3, u(rng) * 0.3, u(rng), false});
    const model::RobotModel dh = model::loadRobotFromString(chainAs(rows, "dh").dump(), "dh");
    const model::RobotModel ao = model::loadRobotFromString(chainAs(rows, "axis_offset").dump(), "ao");
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q(6);
      for (int i = 0; i < 6; ++i) q[i] = u(rng);
      EXPECT_LT((kinematics::toolPose(ao, q).matrix() - kinematics::toolPose(dh, q).matrix()).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

TEST(ForwardKinematics, FlangeOptionDropsTheTool) {
  const model::RobotModel m = model::loadRobot("rv2f");
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  EXPECT_NEAR(kinematics::toolPose(m, q, true).p.z(), 0.865, 1e-12);
  EXPECT_NEAR(kinematics::toolPose(m, q, false).p.z(), 0.965, 1e-12);
}
