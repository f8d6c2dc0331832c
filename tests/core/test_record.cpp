// SPDX-License-Identifier: Apache-2.0
// The recorder's files: t_s from the recording's start beside the engine's clock, the tool
// pose from forward kinematics, and a sidecar finalised at the end (cycles, drops, reason).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "kinematics/ForwardKinematics.hpp"
#include "math/Rotation.hpp"
#include "model/RobotLoader.hpp"
#include "record/CsvRecorder.hpp"

using namespace wb;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string c; std::getline(s, c, ',');) out.push_back(c);
  return out;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& column) const {
    const auto it = std::find(header.begin(), header.end(), column);
    EXPECT_NE(it, header.end()) << column;
    return it == header.end() ? 0.0 : rows.at(row).at(static_cast<std::size_t>(it - header.begin()));
  }
};

Csv readCsv(const std::string& path) {
  std::ifstream f(path);
  Csv c;
  std::string line;
  std::getline(f, line);
  c.header = split(line);
  while (std::getline(f, line)) {
    std::vector<double> v;
    for (const auto& cell : split(line)) v.push_back(std::stod(cell));
    c.rows.push_back(v);
  }
  return c;
}

nlohmann::json readJson(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

engine::CycleSample sample(std::uint64_t cycle, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qCmd) {
  engine::CycleSample s;
  s.cycle = cycle;
  s.t = t;
  s.dof = static_cast<int>(q.size());
  for (int i = 0; i < q.size(); ++i) {
    s.q[static_cast<std::size_t>(i)] = q[i];
    s.qCmd[static_cast<std::size_t>(i)] = qCmd[i];
    s.qRef[static_cast<std::size_t>(i)] = qCmd[i];
  }
  return s;
}

}  // namespace

TEST(Recorder, TimeFromTheStartPoseColumnsAndAFinalisedSidecar) {
  const auto m = std::make_shared<const model::RobotModel>(model::loadRobot("rv2f"));
  const std::string path = testing::TempDir() + "wb_rec_" + std::to_string(getpid()) + ".csv";
  record::CsvRecorder rec;
  std::string err;
  ASSERT_TRUE(rec.open(path, {"rv2f", "sim", "test", 3.5e-3, 6, m}, err)) << err;
  // Open, the sidecar exists and says the recording is not finished (what a crash leaves).
  EXPECT_EQ(readJson(path + ".json")["finished"], false);

  const Eigen::VectorXd q = m->readyPose(), qCmd = q + Eigen::VectorXd::Constant(6, 0.05);
  // The engine has been running for a while: its clock is at 12 s, cycle 3400.
  for (std::uint64_t k = 0; k < 10; ++k) {
    if (k == 6) continue;  // a sample the engine's ring could not take
    engine::CycleSample s = sample(3400 + k, 12.0 + 3.5e-3 * static_cast<double>(k), q, qCmd);
    if (k == 9) s.stop = engine::StopReason::EStop;
    rec.write(s);
  }
  rec.close("stopped by the test");

  const Csv c = readCsv(path);
  ASSERT_EQ(c.rows.size(), 9u);
  EXPECT_EQ(c.header[0], "t_s");
  EXPECT_EQ(c.header[1], "engine_t_s");
  EXPECT_EQ(c.at(0, "t_s"), 0.0);
  EXPECT_DOUBLE_EQ(c.at(0, "engine_t_s"), 12.0);
  EXPECT_NEAR(c.at(8, "t_s"), 9 * 3.5e-3, 1e-12);
  const std::pair<Eigen::VectorXd, std::string> poses[] = {{q, ""}, {qCmd, "_cmd"}};
  for (const auto& [joints, suffix] : poses) {
    const math::Transform T = kinematics::toolPose(*m, joints);
    const Eigen::Vector3d rpy = math::rotationToRpy(T.R);
    EXPECT_NEAR(c.at(3, "x" + suffix + "_m"), T.p.x(), 1e-12);
    EXPECT_NEAR(c.at(3, "y" + suffix + "_m"), T.p.y(), 1e-12);
    EXPECT_NEAR(c.at(3, "z" + suffix + "_m"), T.p.z(), 1e-12);
    EXPECT_NEAR(c.at(3, "roll" + suffix + "_rad"), rpy.x(), 1e-12);
    EXPECT_NEAR(c.at(3, "pitch" + suffix + "_rad"), rpy.y(), 1e-12);
    EXPECT_NEAR(c.at(3, "yaw" + suffix + "_rad"), rpy.z(), 1e-12);
  }
  EXPECT_GT(std::abs(c.at(3, "x_m") - c.at(3, "x_cmd_m")), 1e-4) << "commanded and measured poses differ";

  const nlohmann::json side = readJson(path + ".json");
  EXPECT_EQ(side["finished"], true);
  EXPECT_TRUE(side.contains("end_time_utc"));
  EXPECT_EQ(side["ended_by"], "stopped by the test");
  EXPECT_EQ(side["samples"], 9);
  EXPECT_EQ(side["cycles"], 10);
  EXPECT_EQ(side["samples_dropped"], 1);
  EXPECT_EQ(side["stop_reason"], engine::stopReasonName(engine::StopReason::EStop));
  EXPECT_NEAR(side["duration_s"].get<double>(), 9 * 3.5e-3, 1e-12);
  EXPECT_EQ(side["columns"], record::CsvRecorder::header(6));
  std::remove(path.c_str());
  std::remove((path + ".json").c_str());
}

TEST(Recorder, WithoutAModelTheRobotIsLoadedByName) {
  const std::string path = testing::TempDir() + "wb_rec_name_" + std::to_string(getpid()) + ".csv";
  record::CsvRecorder rec;
  std::string err;
  ASSERT_TRUE(rec.open(path, {"puma560", "sim", "test", 1e-3, 6}, err)) << err;
  rec.write(sample(1, 0.5, Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6)));
  rec.close();
  const Csv c = readCsv(path);
  ASSERT_EQ(c.rows.size(), 1u);
  const math::Transform T = kinematics::toolPose(model::loadRobot("puma560"), Eigen::VectorXd::Zero(6));
  EXPECT_NEAR(c.at(0, "x_m"), T.p.x(), 1e-12);
  // An unknown robot: no pose columns, and the sidecar says why.
  ASSERT_TRUE(rec.open(path, {"no-such-robot", "sim", "test", 1e-3, 6}, err)) << err;
  rec.close();
  const nlohmann::json side = readJson(path + ".json");
  EXPECT_EQ(side["tool_pose"], false);
  EXPECT_NE(side["tool_pose_note"].get<std::string>().find("no tool pose"), std::string::npos);
  EXPECT_EQ(readCsv(path).header.size(), split(record::CsvRecorder::header(6, false)).size());
  std::remove(path.c_str());
  std::remove((path + ".json").c_str());
}
