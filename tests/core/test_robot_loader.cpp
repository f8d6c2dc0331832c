// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "TestRobots.hpp"
#include "model/ModelError.hpp"
#include "model/RobotLoader.hpp"

using namespace wb;
using nlohmann::json;

namespace {

json minimalRobot() {
  return json::parse(R"({
    "name": "mini", "convention": "axis_offset", "units": {"length": "mm", "angle": "deg"},
    "joints": [
      {"name": "A", "xyz": [0, 0, 100], "axis": "z", "limits": {"position": [-90, 90]},
       "link": {"mass": 1.0, "com": [0, 0, 50], "inertia": [1, 1, 1, 0, 0, 0]}},
      {"name": "B", "type": "prismatic", "xyz": [0, 0, 200], "axis": "x", "limits": {"position": [0, 300]}}
    ]})");
}

// Loads `doc` and expects a ModelError whose path and reason contain the given text.
void expectError(const json& doc, const std::string& path, const std::string& reasonPart) {
  try {
    model::loadRobotFromString(doc.dump(), "bad.json");
    FAIL() << "expected an error at " << path;
  } catch (const model::ModelError& e) {
    EXPECT_EQ(e.file(), "bad.json");
    EXPECT_EQ(e.jsonPath(), path) << e.what();
    EXPECT_NE(e.reason().find(reasonPart), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.json: " + path), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(RobotLoader, EveryShippedRobotLoads) {
  for (const auto& name : test::shippedRobots()) {
    const model::RobotModel m = model::loadRobot(name);
    EXPECT_EQ(m.name, name);
    EXPECT_FALSE(m.source.empty()) << name << " must say where its numbers come from";
    EXPECT_EQ(static_cast<int>(m.links.size()), m.dof() + 1);
    for (const auto& j : m.joints) EXPECT_LT(j.limits.min, j.limits.max) << name << " " << j.name;
  }
  const auto listed = model::listRobots();
  for (const auto& name : test::shippedRobots()) EXPECT_NE(std::find(listed.begin(), listed.end(), name), listed.end()) << name;
}

TEST(RobotLoader, ConvertsUnitsToSi) {
  const model::RobotModel m = model::loadRobot("rv2f");
  ASSERT_EQ(m.dof(), 6);
  EXPECT_NEAR(m.joints[0].pre.p.z(), 0.1705, 1e-12);
  EXPECT_NEAR(m.joints[3].pre.p.x(), -0.050, 1e-12);
  EXPECT_NEAR(m.links[1].mass, 3.54, 1e-12);
  EXPECT_NEAR(m.links[3].com.y(), -0.04536, 1e-12);
  EXPECT_NEAR(m.links[2].inertia(0, 0), 3.63e7 * 1e-9, 1e-15);  // g mm^2 -> kg m^2
  EXPECT_NEAR(m.links[0].mass, 7.6, 1e-12);
  EXPECT_NEAR(m.joints[2].limits.max, 2.79253, 1e-9);
  EXPECT_NEAR(m.tool.p.z(), 0.1, 1e-12);

  const model::RobotModel mini = model::loadRobotFromString(minimalRobot().dump(), "mini.json");
  EXPECT_NEAR(mini.joints[0].limits.max, M_PI / 2, 1e-12);  // deg -> rad
  EXPECT_NEAR(mini.joints[1].limits.max, 0.3, 1e-12);       // prismatic limit in mm -> m
  EXPECT_EQ(mini.joints[1].type, model::JointType::Prismatic);
  EXPECT_TRUE(mini.joints[1].axis.isApprox(Eigen::Vector3d::UnitX()));
}

TEST(RobotLoader, InertiaTensorsArePositiveSemidefinite) {
  for (const auto& name : test::shippedRobots()) {
    const model::RobotModel m = model::loadRobot(name);
    for (const auto& l : m.links) {
      EXPECT_TRUE(l.inertia.isApprox(l.inertia.transpose()));
      EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(l.inertia).eigenvalues().minCoeff(), -1e-15);
    }
  }
}

TEST(RobotLoader, MalformedFilesNameFileFieldAndReason) {
  json d = minimalRobot();
  d["joints"][0].erase("limits");
  expectError(d, "/joints/0/limits", "missing required field");

  d = minimalRobot();
  d["joints"][1]["limits"]["position"] = "wide";
  expectError(d, "/joints/1/limits/position", "expected an array");

  d = minimalRobot();
  d["joints"][0]["xyz"] = {1, 2};
  expectError(d, "/joints/0/xyz", "expected 3 numbers");

  d = minimalRobot();
  d["joints"][0]["link"]["mass"] = -2;
  expectError(d, "/joints/0/link/mass", "mass must be >= 0");

  d = minimalRobot();
  d["joints"][0]["link"]["inertia"] = {1, 1, 1, 5, 0, 0};  // |Ixy| > Ixx: an eigenvalue < 0
  expectError(d, "/joints/0/link/inertia", "not positive");

  d = minimalRobot();
  d["joints"][0]["link"]["inertia"] = json::parse("[[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]");
  expectError(d, "/joints/0/link/inertia", "not symmetric");

  d = minimalRobot();
  d["joints"][0]["servo"] = {{"natural_frequency", -5}, {"damping", 1}};
  expectError(d, "/joints/0/servo/natural_frequency", "must be > 0");

  d = minimalRobot();
  d["joints"][0]["servo"] = {{"natural_frequency", 50}};
  expectError(d, "/joints/0/servo/damping", "missing required field");

  d = minimalRobot();
  d["ready_pose"] = {0};
  expectError(d, "/ready_pose", "expected 2 joint values");

  d = minimalRobot();
  d["ready_pose"] = {0, 1000};
  expectError(d, "/ready_pose/1", "outside the limits");

  d = minimalRobot();
  d["joints"][0]["limits"]["position"] = {90, -90};
  expectError(d, "/joints/0/limits/position", "min > max");

  d = minimalRobot();
  d["convention"] = "euler";
  expectError(d, "/convention", "unknown convention 'euler'");

  d = minimalRobot();
  d["joints"][0]["lenght"] = 3;
  expectError(d, "/joints/0/lenght", "unknown field");

  d = minimalRobot();
  d["joints"][1]["name"] = "A";
  expectError(d, "/joints/1/name", "duplicate joint name 'A'");

  d = minimalRobot();
  d["units"]["length"] = "inch";
  expectError(d, "/units/length", "unknown unit 'inch'");

  d = minimalRobot();
  d["joints"][0]["axis"] = {0, 0, 0};
  expectError(d, "/joints/0/axis", "zero length");

  d = minimalRobot();
  d["joints"] = json::array();
  expectError(d, "/joints", "at least one joint");

  d = minimalRobot();
  d["joints"][0]["limits"]["velocity"] = "fast";
  expectError(d, "/joints/0/limits/velocity", "expected a number, got string");
}

TEST(RobotLoader, BadJsonAndMissingFiles) {
  EXPECT_THROW(model::loadRobotFromString("{ not json", "x.json"), model::ModelError);
  try {
    model::loadRobotFile("/nonexistent/robot.json");
    FAIL();
  } catch (const model::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.json: cannot open file"), std::string::npos);
  }
  try {
    model::loadRobot("no_such_robot");
    FAIL();
  } catch (const model::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("rv2f"), std::string::npos) << "lists the shipped robots: " << e.what();
  }
}

TEST(RobotLoader, LoadsAFileByPathAndFromTheSearchPath) {
  const std::string dir = testing::TempDir() + "wb_robot_path";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/mini.json") << minimalRobot().dump();
  EXPECT_EQ(model::loadRobot(dir + "/mini.json").dof(), 2);
  setenv("WB_ROBOT_PATH", dir.c_str(), 1);
  EXPECT_EQ(model::loadRobot("mini").name, "mini");
  const auto names = model::listRobots();
  EXPECT_NE(std::find(names.begin(), names.end(), "mini"), names.end());
  unsetenv("WB_ROBOT_PATH");
}
