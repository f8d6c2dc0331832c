// SPDX-License-Identifier: Apache-2.0
// workbench-cli's contract, exercised through the real binary.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <sstream>
#include <set>
#include <vector>

#include "kinematics/ForwardKinematics.hpp"
#include "math/Rotation.hpp"
#include "model/RobotLoader.hpp"

using nlohmann::json;

namespace {

struct CliRun {
  int code = -1;
  std::string out, err;
};

CliRun cli(const std::string& args) {
  // One file per call: ctest runs these tests in parallel processes.
  static int calls = 0;
  const std::string errFile = testing::TempDir() + "wb_cli_stderr_" + std::to_string(getpid()) + "_" + std::to_string(++calls) +
                              ".txt";
  const std::string cmd = std::string(WB_CLI) + " " + args + " 2>" + errFile;
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(errFile);
  std::stringstream ss;
  ss << e.rdbuf();
  r.err = ss.str();
  std::remove(errFile.c_str());
  return r;
}

/// Start `argv[0]` with arguments in the background (stdout to `out` when given).
pid_t spawn(const std::vector<std::string>& argv, const std::string& out = "") {
  const pid_t pid = fork();
  if (pid != 0) return pid;
  if (!out.empty() && !freopen(out.c_str(), "w", stdout)) _exit(126);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  execv(args[0], args.data());
  _exit(127);
}

json parse(const CliRun& r) {
  try {
    return json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << r.out << " (" << e.what() << ")";
    return json();
  }
}

}  // namespace

TEST(Cli, RobotsListsEveryShippedRobot) {
  const CliRun r = cli("robots --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  std::set<std::string> names;
  for (const auto& rb : j["robots"]) {
    names.insert(rb["name"]);
    EXPECT_EQ(rb["joints"].size(), rb["dof"].get<std::size_t>());
    for (const auto& jt : rb["joints"]) {
      EXPECT_TRUE(jt["type"] == "revolute" || jt["type"] == "prismatic");
      EXPECT_LT(jt["limits"]["position"][0].get<double>(), jt["limits"]["position"][1].get<double>());
    }
  }
  for (const char* n : {"rv2f", "stanford", "irp6", "puma560", "twolink", "ur5e", "ur10e", "panda", "iiwa14", "irb120", "rv4f", "rv7f"})
    EXPECT_TRUE(names.count(n)) << n;
  EXPECT_EQ(j["robots"][2]["convention"].get<std::string>().empty(), false);
}

TEST(Cli, FkGivesThePublishedPuma560Flange) {
  const CliRun r = cli("fk --robot puma560 --q 0,0,0,0,0,0 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  EXPECT_NEAR(j["position"][0].get<double>(), 0.4521, 1e-12);
  EXPECT_NEAR(j["position"][1].get<double>(), -0.15005, 1e-12);
  EXPECT_NEAR(j["position"][2].get<double>(), 0.4318, 1e-12);
  ASSERT_EQ(j["T"].size(), 4u);
  EXPECT_EQ(j["T"][0].size(), 4u);
  EXPECT_NEAR(j["T"][0][3].get<double>(), 0.4521, 1e-12);  // row-major: translation in the last column
  EXPECT_EQ(j["rpy"].size(), 3u);
}

// A robot file whose bytes are not UTF-8 (a corrupted copy, a file saved in Latin-1): --json
// still prints JSON, a refusal names the file, and the program never aborts.
TEST(Cli, JsonOutputSurvivesBytesThatAreNotUtf8) {
  std::ifstream in(std::string(WB_RESOURCE_DIR) + "/robots/rv2f.json");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string good = ss.str();
  const std::string dir = testing::TempDir() + "wb_utf8_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  struct Case {
    std::string name, text;
    int code;
  };
  std::string badKey = good, badName = good;
  badKey.insert(badKey.find("\"joints\"") + 1, "\x80");                  // refused: an unknown key, quoted
  badName.replace(badName.find("\"J1\""), 4, "\"J\xe9\"");            // refused: a Latin-1 joint name
  std::string notJson = good;
  notJson.insert(notJson.find("\"name\""), "\xff\xfe");                 // refused: not JSON at all
  for (const Case& c : {Case{"bad-key.json", badKey, 2}, Case{"latin1-name.json", badName, 2}, Case{"not-json.json", notJson, 2}}) {
    const std::string path = dir + "/" + c.name;
    std::ofstream(path, std::ios::binary) << c.text;
    const CliRun r = cli("fk --robot " + path + " --q 0,0,0,0,0,0 --json");
    EXPECT_EQ(r.code, c.code) << c.name << ": " << r.err;
    const json j = parse(r);
    if (c.code == 2) {
      ASSERT_TRUE(j.contains("error")) << r.out;
      EXPECT_NE(j["error"].get<std::string>().find(c.name), std::string::npos) << j["error"];
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(Cli, FkFlangeAndToolDifferForTheRv2f) {
  const json tool = parse(cli("fk --robot rv2f --q 0,0,0,0,0,0 --json"));
  const json flange = parse(cli("fk --robot rv2f --q 0,0,0,0,0,0 --flange --json"));
  EXPECT_NEAR(tool["position"][2].get<double>(), 0.965, 1e-12);
  EXPECT_NEAR(flange["position"][2].get<double>(), 0.865, 1e-12);
}

TEST(Cli, FkWarnsAboutJointsOutsideTheirLimits) {
  const CliRun r = cli("fk --robot rv2f --q 0,0,-0.5,0,0,0 --json");
  ASSERT_EQ(r.code, 0);
  const json j = parse(r);
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_NE(j["warnings"][0].get<std::string>().find("J3"), std::string::npos);
}

TEST(Cli, JacobianAndSingularity) {
  CliRun r = cli("jacobian --robot rv2f --q 0.1,0.2,1.0,0.3,0.0,0.2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  json j = parse(r);
  ASSERT_EQ(j["J"].size(), 6u);
  EXPECT_EQ(j["J"][0].size(), 6u);
  EXPECT_LT(j["sigma_min"].get<double>(), 1e-9);
  EXPECT_TRUE(j["singular"].get<bool>());
  r = cli("jacobian --robot rv2f --q 0.1,0.2,1.0,0.3,0.8,0.2 --json");
  j = parse(r);
  EXPECT_GT(j["manipulability"].get<double>(), 1e-6);
  EXPECT_FALSE(j["singular"].get<bool>());
}

TEST(Cli, IkRoundTripsThroughFk) {
  const json fk = parse(cli("fk --robot rv2f --q 0.2,0.3,1.1,-0.4,0.7,0.5 --json"));
  std::ostringstream pose;
  pose.precision(17);
  for (int k = 0; k < 3; ++k) pose << fk["position"][k].get<double>() << ",";
  for (int k = 0; k < 3; ++k) pose << fk["rpy"][k].get<double>() << (k < 2 ? "," : "");
  const CliRun r = cli("ik --robot rv2f --pose " + pose.str() + " --seed 0.2,0.3,1.1,-0.4,0.7,0.5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  EXPECT_TRUE(j["reachable"].get<bool>());
  EXPECT_LT(j["residual"].get<double>(), 1e-9);
  ASSERT_GE(j["solutions"].size(), 2u);
  const double expect[6] = {0.2, 0.3, 1.1, -0.4, 0.7, 0.5};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(j["solutions"][0][i].get<double>(), expect[i], 1e-9);
  EXPECT_EQ(j["configurations"].size(), j["solutions"].size());
}

TEST(Cli, IkReportsUnreachablePoses) {
  const CliRun r = cli("ik --robot rv2f --pose 2,0,0.5,0,0,0 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  EXPECT_FALSE(j["reachable"].get<bool>());
  EXPECT_GT(j["residual"].get<double>(), 0.5);
  EXPECT_TRUE(j["solutions"].empty());
  EXPECT_FALSE(j["message"].get<std::string>().empty());
}

TEST(Cli, BadInputIsAClearMessageAndExitCode2) {
  struct Case {
    std::string args, needle;
  } cases[] = {
      {"fk --robot rv2f --q 1,2,3", "has 6 joints, got 3"},
      {"fk --robot rv2f --q 1,2,x,4,5,6", "value 3 ('x') is not a number"},
      {"fk --robot no_such_arm --q 1", "unknown robot"},
      {"ik --robot rv2f --pose 1,2,3", "expected x,y,z,roll,pitch,yaw"},
      {"fk --robot rv2f", "--q is required"},
      {"teleport", "teleport"},
      {"fk --robot /nonexistent.json --q 1", "cannot open file"},
  };
  for (const auto& c : cases) {
    const CliRun r = cli(c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << " -> " << r.err;
    const CliRun rj = cli(c.args + " --json");
    EXPECT_EQ(rj.code, 2) << c.args;
    const json j = parse(rj);
    ASSERT_TRUE(j.contains("error")) << c.args;
    EXPECT_NE(j["error"].get<std::string>().find(c.needle), std::string::npos) << c.args;
  }
}

TEST(Cli, HelpIsAvailableForEveryCommand) {
  for (const char* c : {"", "robots ", "fk ", "jacobian ", "ik ", "dynamics ", "fd ", "integrators ", "trajectory "}) {
    const CliRun r = cli(std::string(c) + "--help");
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << c;
  }
  EXPECT_NE(cli("fk --help").out.find("--flange"), std::string::npos);
}

TEST(Cli, RobotByPath) {
  const std::string path = std::string(WB_RESOURCE_DIR) + "/robots/twolink.json";
  const json j = parse(cli("fk --robot " + path + " --q 0,0 --json"));
  EXPECT_NEAR(j["position"][0].get<double>(), 2.0, 1e-12);
}

TEST(Cli, DynamicsGivesThePublishedPuma560Gravity) {
  const CliRun r = cli("dynamics --robot puma560 --q 0,0.7853981633974483,3.141592653589793,0,0.7853981633974483,0 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  const double expected[6] = {0, 31.6399, 6.0351, 0, 0.0283, 0};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(j["g"][i].get<double>(), expected[i], 5e-5);
    EXPECT_NEAR(j["tau"][i].get<double>(), expected[i], 5e-5);  // at rest tau = g
    EXPECT_NEAR(j["c"][i].get<double>(), 0.0, 1e-12);
  }
  ASSERT_EQ(j["M"].size(), 6u);
  ASSERT_EQ(j["C"].size(), 6u);
  for (int r2 = 0; r2 < 6; ++r2)
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(j["M"][r2][c].get<double>(), j["M"][c][r2].get<double>(), 1e-12);
}

TEST(Cli, FdInvertsDynamics) {
  const std::string q = "--q 0.1,0.2,0.3,0.4,0.5,0.6 --qd 0.3,-0.2,0.1,0.5,-0.4,0.2";
  const json d = parse(cli("dynamics --robot rv2f " + q + " --qdd 1,-1,2,-2,0.5,3 --json"));
  std::ostringstream tau;
  tau.precision(17);
  for (int i = 0; i < 6; ++i) tau << (i ? "," : "") << d["tau"][i].get<double>();
  const CliRun r = cli("fd --robot rv2f " + q + " --tau " + tau.str() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json f = parse(r);
  const double qdd[6] = {1, -1, 2, -2, 0.5, 3};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(f["qdd"][i].get<double>(), qdd[i], 1e-8);
}

TEST(Cli, DynamicsOptionsAndErrors) {
  const json flat = parse(cli("dynamics --robot twolink --q 0,0 --gravity 0,0,-9.81 --json"));
  EXPECT_NEAR(flat["g"][0].get<double>(), 0.0, 1e-12);  // gravity along the joint axes
  const json up = parse(cli("dynamics --robot twolink --q 0,0 --json"));
  EXPECT_NEAR(up["g"][0].get<double>(), 9.81 * 3, 1e-12);
  const json motors = parse(cli("dynamics --robot puma560 --q 0,0,0,0,0,0 --with-motors --json"));
  const json rigid = parse(cli("dynamics --robot puma560 --q 0,0,0,0,0,0 --json"));
  EXPECT_NEAR(motors["M"][0][0].get<double>() - rigid["M"][0][0].get<double>(), 200e-6 * 62.6111 * 62.6111, 1e-9);

  CliRun r = cli("dynamics --robot twolink --q 0,0 --with-motors");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("has no motor data"), std::string::npos);
  r = cli("dynamics --robot rv2f --q 0,0,0,0,0,0 --gravity 0,-9.81");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--gravity: expected gx,gy,gz"), std::string::npos);
  r = cli("fd --robot rv2f --q 0,0,0,0,0,0 --tau 1,2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--tau: robot rv2f has 6 joints, got 2 values"), std::string::npos);
}

TEST(Cli, IntegratorsReproduceTheThesisOrdering) {
  const CliRun r = cli("integrators --robot stanford --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  EXPECT_DOUBLE_EQ(j["horizon"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(j["step"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(j["reference"]["step"].get<double>(), 0.001);
  ASSERT_EQ(j["methods"].size(), 4u);
  std::map<std::string, double> err;
  std::map<std::string, long> evals;
  for (const auto& m : j["methods"]) {
    err[m["method"]] = m["max_error"];
    evals[m["method"]] = m["evaluations"];
    EXPECT_GT(m["rms_error"].get<double>(), 0.0);
  }
  EXPECT_GT(err["euler"], err["ode3"]);
  EXPECT_GT(err["ode3"], err["ode4"]);
  EXPECT_GE(err["ode4"], err["ode5"]);
  EXPECT_EQ(evals["euler"], 400);  // 4 s / 0.01 s, one evaluation a step
  EXPECT_EQ(evals["ode5"], 2400);
  EXPECT_EQ(cli("integrators --step 0.0015").code, 2);  // not a multiple of the reference step
}

TEST(Cli, TrajectoryFollowsTheJsonContract) {
  const std::string csv = testing::TempDir() + "wb_traj_" + std::to_string(getpid()) + ".csv";
  const CliRun r = cli("trajectory --robot rv2f --preset helix --method spline3 --samples 201 --csv " + csv + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  ASSERT_EQ(j["knots"]["t"].size(), 6u);  // the preset's 6 knots
  EXPECT_EQ(j["knots"]["q"][0].size(), 6u);
  EXPECT_EQ(j["knots"]["x"][0].size(), 3u);
  const json& s = j["samples"];
  for (const char* key : {"t", "q", "qd", "qdd", "x", "x_ref", "error"}) EXPECT_EQ(s[key].size(), 201u) << key;
  double mx = 0;
  for (const auto& e : s["error"]) mx = std::max(mx, e.get<double>());
  EXPECT_DOUBLE_EQ(mx, j["max_error"].get<double>());
  EXPECT_LE(j["rms_error"].get<double>(), mx);
  EXPECT_LT(s["error"][0].get<double>(), 1e-9);  // a knot
  std::ifstream f(csv);
  std::string header;
  std::getline(f, header);
  EXPECT_NE(header.find("J1 q [rad]"), std::string::npos);
  EXPECT_NE(header.find("error [m]"), std::string::npos);
  int lines = 0;
  for (std::string line; std::getline(f, line);) ++lines;
  EXPECT_EQ(lines, 201);
  std::remove(csv.c_str());
}

TEST(Cli, TrajectoryCompareRunsEveryMethodOnBothRobots) {
  for (const char* robot : {"irp6", "rv2f"})
    for (const char* preset : {"line", "helix", "ellipse"})
      for (const char* placement : {"time", "curvature"}) {
        const CliRun r = cli(std::string("trajectory --robot ") + robot + " --preset " + preset + " --knot-placement " +
                             placement + " --compare --json");
        ASSERT_EQ(r.code, 0) << robot << " " << preset << ": " << r.err;
        const json j = parse(r);
        ASSERT_EQ(j["methods"].size(), 5u);
        for (const auto& m : j["methods"]) {
          EXPECT_GT(m["max_error"].get<double>(), 0.0);
          EXPECT_TRUE(m["violations"].is_array());
        }
        if (std::string(preset) == "ellipse" && std::string(robot) == "irp6") {
          // The thesis's U, V are orthonormalised, and that is said.
          ASSERT_FALSE(j["warnings"].empty()) << robot << " " << placement << ": " << r.out;
          EXPECT_NE(j["warnings"][0].get<std::string>().find("Gram-Schmidt"), std::string::npos);
        } else if (std::string(robot) == "rv2f" && std::string(placement) == "time") {
          // The RV-2F presets as shipped (time placement) start clean.
          for (const auto& w : j["warnings"]) ADD_FAILURE() << robot << " " << preset << ": " << w;
        }
      }
}

TEST(Cli, TrajectoryErrorsAreClear) {
  struct Case {
    std::string args, needle;
  } cases[] = {
      {"trajectory --robot rv2f --preset irp6-line", "knot 5 of 11"},  // the thesis line is beyond the RV-2F
      {"trajectory --robot rv2f --path helix --centre 0.35,0,0.3 --a 0 --b 0.1", "radii a and b must be positive"},
      {"trajectory --robot rv2f --preset helix --duration -1", "duration must be a positive"},
      {"trajectory --robot rv2f --preset helix --method cubic", "'cubic' is not one of"},
      {"trajectory --robot rv2f --preset nosuch", "preset 'nosuch' not found"},
      {"trajectory --robot rv2f", "give --preset NAME or --path"},
      {"trajectory --robot rv2f --preset helix --knots 1", "at least 2"},
  };
  for (const auto& c : cases) {
    const CliRun r = cli(c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << " -> " << r.err;
  }
}

// --- the engine: run and jitter ---

TEST(CliRun, RejectsBadArgumentsClearly) {
  CliRun r = cli("run --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(parse(r)["error"].get<std::string>().find("exactly one of --hold"), std::string::npos);
  r = cli("run --link tcp://x --hold 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown link 'tcp://x'"), std::string::npos) << r.err;
  r = cli("run --link melfa://127.0.0.1:99999 --hold 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad port"), std::string::npos) << r.err;
  r = cli("run --link melfa://127.0.0.1:9 --hold 1 --virtual-time");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--virtual-time needs --link sim"), std::string::npos) << r.err;
  r = cli("run --hold 1 --start 0,0,-1,0,0,0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("J3"), std::string::npos) << r.err;
  r = cli("run --trajectory /nonexistent.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot open"), std::string::npos) << r.err;
}

TEST(CliRun, NoControllerOnThePortIsAClearError) {
  // Port 9 (discard) on loopback: nothing answers.
  const CliRun r = cli("run --link melfa://127.0.0.1:9 --hold 1 --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(parse(r)["error"].get<std::string>().find("no reply from 127.0.0.1:9"), std::string::npos);
}

TEST(CliRun, VirtualTimePresetRunRecordsCsvAndSidecar) {
  const std::string csv = testing::TempDir() + "wb_run_" + std::to_string(getpid()) + ".csv";
  const CliRun r = cli("run --preset rv2f-line --virtual-time --record " + csv + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  EXPECT_TRUE(j["completed"].get<bool>());
  EXPECT_EQ(j["stop_reason"], "none");
  EXPECT_GT(j["cycles"].get<int>(), 100);
  EXPECT_EQ(j["overruns"], 0);
  EXPECT_LT(j["max_tracking_error_rad"].get<double>(), 0.3);
  std::ifstream f(csv);
  std::string header, line;
  std::getline(f, header);
  EXPECT_EQ(header.rfind("t_s,engine_t_s,q1_rad,", 0), 0u) << header;
  EXPECT_NE(header.find("wake_latency_us,compute_us"), std::string::npos);
  EXPECT_NE(header.find(
                ",x_cmd_m,y_cmd_m,z_cmd_m,roll_cmd_rad,pitch_cmd_rad,yaw_cmd_rad,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,"),
            std::string::npos)
      << header;
  std::vector<std::string> names;
  {
    std::stringstream hs(header);
    for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  }
  auto col = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  const auto m = wb::model::loadRobot("rv2f");
  int rows = 0, columns = 0;
  double maxPoseGap = 0;
  while (std::getline(f, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::stod(c));
    if (rows == 0) {
      EXPECT_EQ(v[col("t_s")], 0.0) << "t_s starts with the recording";
    }
    EXPECT_LE(v[col("t_s")], v[col("engine_t_s")] + 1e-12);
    if (rows % 50 == 0) {
      // The pose columns are the tool's forward kinematics of the measured joints.
      Eigen::VectorXd q(6);
      for (int i = 0; i < 6; ++i) q[i] = v[col("q" + std::to_string(i + 1) + "_rad")];
      const auto T = wb::kinematics::toolPose(m, q);
      const Eigen::Vector3d rpy = wb::math::rotationToRpy(T.R);
      maxPoseGap = std::max({maxPoseGap, (T.p - Eigen::Vector3d(v[col("x_m")], v[col("y_m")], v[col("z_m")])).norm(),
                             (rpy - Eigen::Vector3d(v[col("roll_rad")], v[col("pitch_rad")], v[col("yaw_rad")])).norm()});
    }
    ++rows;
    columns = 1 + static_cast<int>(std::count(line.begin(), line.end(), ','));
  }
  EXPECT_LT(maxPoseGap, 1e-9);
  EXPECT_EQ(rows, j["cycles"].get<int>());
  EXPECT_EQ(columns, 1 + std::count(header.begin(), header.end(), ','));
  std::ifstream side(csv + ".json");
  const json meta = json::parse(side);
  EXPECT_EQ(meta["robot"], "rv2f");
  EXPECT_EQ(meta["link"], "sim");
  EXPECT_DOUBLE_EQ(meta["period_s"].get<double>(), 3.5e-3);
  EXPECT_TRUE(meta.contains("start_time_utc"));
  EXPECT_TRUE(meta.contains("version"));
  // Finalised when the run ended.
  EXPECT_EQ(meta["finished"], true);
  EXPECT_TRUE(meta.contains("end_time_utc"));
  EXPECT_EQ(meta["cycles"], j["cycles"]);
  EXPECT_EQ(meta["samples"], j["cycles"]);
  EXPECT_EQ(meta["samples_dropped"], 0);
  EXPECT_EQ(meta["stop_reason"], "none");
  EXPECT_EQ(meta["tool_pose"], true);
  std::remove(csv.c_str());
  std::remove((csv + ".json").c_str());
}

TEST(CliRun, VirtualTimeRunsRecordIdenticalFiles) {
  const std::string a = testing::TempDir() + "wb_det_a_" + std::to_string(getpid()) + ".csv";
  const std::string b = testing::TempDir() + "wb_det_b_" + std::to_string(getpid()) + ".csv";
  ASSERT_EQ(cli("run --preset rv2f-helix --method bspline2 --virtual-time --record " + a).code, 0);
  ASSERT_EQ(cli("run --preset rv2f-helix --method bspline2 --virtual-time --record " + b).code, 0);
  auto slurp = [](const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  const std::string ta = slurp(a), tb = slurp(b);
  EXPECT_GT(ta.size(), 10000u);
  EXPECT_TRUE(ta == tb) << "bit-identical logs";
  for (const auto& p : {a, b}) {
    std::remove(p.c_str());
    std::remove((p + ".json").c_str());
  }
}

TEST(CliRun, RecordingSurvivesKillNine) {
  const std::string csv = testing::TempDir() + "wb_kill_" + std::to_string(getpid()) + ".csv";
  const pid_t pid = spawn({WB_CLI, "run", "--hold", "30", "--record", csv});
  ASSERT_GT(pid, 0);
  // Wait until the recording has rows (bounded), then let it run a little more.
  for (int k = 0; k < 200; ++k) {
    std::ifstream f(csv);
    std::string l1, l2;
    if (std::getline(f, l1) && std::getline(f, l2)) break;
    usleep(20000);
  }
  usleep(600000);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  std::ifstream f(csv);
  std::string header, line, last;
  std::getline(f, header);
  const auto columns = std::count(header.begin(), header.end(), ',');
  int rows = 0;
  while (std::getline(f, line)) {
    ASSERT_EQ(std::count(line.begin(), line.end(), ','), columns) << "every line complete: " << line;
    last = line;
    ++rows;
  }
  EXPECT_GT(rows, 100) << "0.6 s at 286 Hz minus at most ~100 ms unflushed";
  std::remove(csv.c_str());
  std::remove((csv + ".json").c_str());
}

TEST(CliRun, RunsAgainstMelfaSimEndToEnd) {
  // Start melfa-sim on a free port, read the port, run a preset over UDP, stop it.
  const std::string portFile = testing::TempDir() + "wb_msim_" + std::to_string(getpid()) + ".txt";
  const pid_t pid = spawn({WB_MELFA_SIM, "--port", "0"}, portFile);
  ASSERT_GT(pid, 0);
  int port = 0;
  for (int k = 0; k < 200 && port == 0; ++k) {
    std::ifstream f(portFile);
    std::string l;
    if (std::getline(f, l) && l.find("127.0.0.1:") != std::string::npos) port = std::atoi(l.c_str() + l.find("127.0.0.1:") + 10);
    else usleep(10000);
  }
  ASSERT_GT(port, 0);
  const CliRun r = cli("run --link melfa://127.0.0.1:" + std::to_string(port) + " --preset rv2f-line --json");
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  std::remove(portFile.c_str());
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const json j = parse(r);
  EXPECT_EQ(j["link"], "melfa://127.0.0.1:" + std::to_string(port));
  EXPECT_TRUE(j["completed"].get<bool>());
  EXPECT_EQ(j["rejected_by_controller"], 0);
  EXPECT_GT(j["wake_latency_s"]["count"].get<int>(), 100);
}

TEST(CliJitter, ReportsBareLoopAndEnginePercentiles) {
  const CliRun r = cli("jitter --seconds 0.3 --period-ms 2 --load 1 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  for (const char* k : {"bare_loop_wake_latency_s", "engine_wake_latency_s", "engine_compute_s"}) {
    const json& p = j[k];
    EXPECT_GT(p["count"].get<int>(), 100) << k;
    EXPECT_LE(p["min"].get<double>(), p["p50"].get<double>()) << k;
    EXPECT_LE(p["p50"].get<double>(), p["p99"].get<double>()) << k;
    EXPECT_LE(p["p99"].get<double>(), p["p99_9"].get<double>()) << k;
    EXPECT_LE(p["p99_9"].get<double>(), p["max"].get<double>()) << k;
  }
  EXPECT_EQ(j["load_threads"], 1);
  EXPECT_TRUE(j["ratio_engine_to_bare"].contains("p99"));
  EXPECT_EQ(cli("jitter --seconds -1").code, 2);
}

TEST(MelfaSimCli, HelpDocumentsEveryFaultAndBadArgumentsFail) {
  FILE* p = popen((std::string(WB_MELFA_SIM) + " --help 2>&1").c_str(), "r");
  std::string help;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) help.append(buf.data(), n);
  EXPECT_EQ(WEXITSTATUS(pclose(p)), 0);
  for (const char* flag : {"--loss", "--delay-ms", "--jitter-ms", "--burst-loss", "--corrupt", "--duplicate", "--reorder",
                           "--stop-after", "--port", "--period-ms", "--seed"})
    EXPECT_NE(help.find(flag), std::string::npos) << flag;
  EXPECT_NE(help.find("reserve"), std::string::npos) << "documents where rejections are reported";
  p = popen((std::string(WB_MELFA_SIM) + " --loss 2 2>&1").c_str(), "r");
  std::string err;
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) err.append(buf.data(), n);
  EXPECT_NE(WEXITSTATUS(pclose(p)), 0);
  EXPECT_NE(err.find("--loss"), std::string::npos) << err;
  p = popen((std::string(WB_MELFA_SIM) + " --robot nosuchrobot 2>&1").c_str(), "r");
  err.clear();
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) err.append(buf.data(), n);
  EXPECT_EQ(WEXITSTATUS(pclose(p)), 2);
  EXPECT_NE(err.find("nosuchrobot"), std::string::npos) << err;
}

TEST(CliExperiment, ControllersComparisonMakesPhysicalSense) {
  const CliRun r = cli("experiment controllers --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  EXPECT_EQ(j["robot"], "puma560");
  EXPECT_EQ(j["plant"], "motors+friction");
  std::map<std::string, json> byName;
  for (const auto& c : j["controllers"]) {
    EXPECT_TRUE(c["healthy"].get<bool>()) << c["name"];
    byName[c["name"].get<std::string>()] = c;
  }
  ASSERT_EQ(byName.size(), 9u);
  auto v = [&](const char* name, const char* key) { return byName.at(name)[key].get<double>(); };
  EXPECT_LT(v("adaptive-slotine-li", "max_error_rad"), 0.1 * v("pd", "max_error_rad"));
  EXPECT_LT(v("pd+neural", "final_error_rad"), v("pd", "final_error_rad")) << "the network takes up the gravity load";
  EXPECT_LT(v("computed-torque-pd", "max_error_rad"), 0.1 * v("pd", "max_error_rad"));
  EXPECT_LT(v("pd+gravity", "final_error_rad"), 0.01 * v("pd", "final_error_rad")) << "gravity compensation removes the sag";
  EXPECT_LT(v("pid", "final_error_rad"), v("pd", "final_error_rad"));
  EXPECT_LT(v("lqr", "final_error_rad"), 1e-3);
  const CliRun bad = cli("experiment nonsense");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("unknown experiment 'nonsense'"), std::string::npos) << bad.err;
  EXPECT_EQ(cli("experiment controllers --bandwidth -3").code, 2);
}

TEST(CliExperiment, TheFullHorizonMpcRunsEveryExperimentInTheSameShape) {
  const CliRun r = cli("experiment nmpc-obstacles --solver all --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  ASSERT_EQ(j["runs"].size(), 3u);
  EXPECT_EQ(j["runs"][2]["solver"], "ddp");
  const auto& ddp = j["runs"][2];
  for (const auto& o : ddp["obstacles"]) EXPECT_FALSE(o["entered"].get<bool>());
  EXPECT_LE(ddp["final_error_rad"].get<double>(), 1e-3);
  EXPECT_LE(ddp["rms_tracking_error_rad"].get<double>(), j["runs"][1]["rms_tracking_error_rad"].get<double>());
  for (const auto& [key, value] : j["runs"][1].items()) EXPECT_TRUE(ddp.contains(key)) << key;
  const CliRun h = cli("experiment nmpc-horizons --solver ddp --robot twolink --json");
  ASSERT_EQ(h.code, 0) << h.err;
  const json hj = parse(h);
  EXPECT_EQ(hj["solver"], "ddp");
  ASSERT_EQ(hj["runs"].size(), 2u);
  EXPECT_LT(hj["runs"][1]["rms_error_rad"].get<double>(), 1e-3) << "90 ms follows the sweep";
  const CliRun bad = cli("experiment nmpc-obstacles --solver newton");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("'newton' is not powell, lm, ddp, both or all"), std::string::npos) << bad.err;
}

TEST(CliExperiment, NmpcObstaclesNeverEntersAnObstacleWithEitherSolver) {
  const CliRun r = cli("experiment nmpc-obstacles --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  ASSERT_EQ(j["runs"].size(), 2u) << "powell and lm by default";
  EXPECT_EQ(j["runs"][0]["solver"], "powell");
  EXPECT_EQ(j["runs"][1]["solver"], "lm");
  for (const auto& run : j["runs"]) {
    ASSERT_EQ(run["obstacles"].size(), 2u);
    for (const auto& o : run["obstacles"]) {
      EXPECT_FALSE(o["entered"].get<bool>());
      EXPECT_GT(o["min_distance_rad"].get<double>(), 0);
    }
    EXPECT_FALSE(run["stopped"].get<bool>());
    EXPECT_LE(run["final_error_rad"].get<double>(), 1e-3) << "the compact box term lets the arm return to the path";
    const auto& st = run["step_time_us"];
    EXPECT_LE(st["p50"].get<double>(), st["p99"].get<double>());
    EXPECT_LE(st["p99"].get<double>(), st["p99_9"].get<double>());
    EXPECT_LE(st["p99_9"].get<double>(), st["max"].get<double>());
  }
  const CliRun sph = cli("experiment nmpc-obstacles --obstacles spheres --solver lm --json");
  ASSERT_EQ(sph.code, 0) << sph.err;
  const json s = parse(sph);
  ASSERT_EQ(s["runs"].size(), 1u);
  for (const auto& o : s["runs"][0]["obstacles"]) EXPECT_GT(o["min_clearance_m"].get<double>(), 0);
  EXPECT_EQ(j["box_term"], "compact");
  const CliRun th = cli("experiment nmpc-obstacles --box-term thesis --solver lm --json");
  ASSERT_EQ(th.code, 0) << th.err;
  EXPECT_EQ(parse(th)["box_term"], "thesis");
  EXPECT_GT(parse(th)["runs"][0]["final_error_rad"].get<double>(), 0.01) << "appendix D's tails hold the arm short";
  for (const char* bad : {"--solver newton", "--horizon 50ms", "--obstacles cubes", "--box-term soft"}) {
    const CliRun b = cli(std::string("experiment nmpc-obstacles ") + bad);
    EXPECT_EQ(b.code, 2) << bad;
    EXPECT_NE(b.err.find(std::string(bad).substr(2, std::string(bad).find(' ') - 2)), std::string::npos) << b.err;
  }
}

TEST(CliExperiment, NmpcHorizonsComparesBothPresets) {
  const CliRun r = cli("experiment nmpc-horizons --solver lm --robot twolink --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  ASSERT_EQ(j["runs"].size(), 2u);
  EXPECT_EQ(j["runs"][0]["horizon"], "20ms");
  EXPECT_EQ(j["runs"][1]["horizon"], "90ms");
  EXPECT_LT(j["runs"][0]["rms_error_rad"].get<double>(), j["runs"][1]["rms_error_rad"].get<double>());
  EXPECT_EQ(cli("experiment nmpc-horizons --robot nosuchrobot").code, 2);
}

namespace {
std::string visionDir(const std::string& tag) {
  const std::string d = testing::TempDir() + "wb_vision_" + tag + "_" + std::to_string(getpid());
  std::system(("rm -rf '" + d + "' && mkdir -p '" + d + "'").c_str());
  return d;
}
std::string list(const std::string& dir, const std::string& suffix) {
  std::string out;
  for (const char* c : {"rv2f-above", "rv2f-behind", "rv2f-right"}) out += (out.empty() ? "" : ",") + dir + "/" + c + suffix;
  return out;
}
}  // namespace

TEST(CliVision, SynthThenDetectFindsTheScenesSpheresWithEveryMethod) {
  const std::string d = visionDir("detect");
  {
    std::ofstream scene(d + "/scene.json");
    scene << R"({"q": [0.4, 0, 1.5708, 0, 1.5708, 0], "noise": 2,
                 "spheres": [{"centre": [0.35, -0.3, 0.04], "radius": 0.04},
                             {"centre": [0.6, 0.3, 0.05], "radius": 0.05, "colour": [40, 60, 200]}]})";
  }
  const CliRun synth = cli("vision synth --scene " + d + "/scene.json --out " + d + "/img --json");
  ASSERT_EQ(synth.code, 0) << synth.err;
  const json js = parse(synth);
  ASSERT_EQ(js["cameras"].size(), 3u);
  ASSERT_EQ(js["truth"].size(), 2u);
  for (const char* method : {"scharr-diff", "diff", "running-average", "mog2"}) {
    const CliRun r = cli("vision detect --background " + list(d + "/img", "-background.png") + " --frames " +
                         list(d + "/img", "-frame.png") + " --q 0.4,0,1.5708,0,1.5708,0 --method " + method + " --json");
    ASSERT_EQ(r.code, 0) << method << ": " << r.err;
    const json j = parse(r);
    ASSERT_EQ(j["obstacles"].size(), 2u) << method << " " << j.dump();
    ASSERT_EQ(j["cameras"].size(), 3u);
    for (const auto& c : j["cameras"]) {
      EXPECT_EQ(c["blobs"].size(), 2u) << method;
      EXPECT_GT(c["ms"].get<double>(), 0.0);
      for (const auto& b : c["blobs"]) EXPECT_GT(b["area"].get<double>(), 25.0);
    }
    for (const auto& truth : js["truth"]) {
      double best = 1e9;
      json nearest;
      for (const auto& o : j["obstacles"]) {
        double d2 = 0;
        for (int k = 0; k < 3; ++k) d2 += std::pow(o["position"][k].get<double>() - truth["position"][k].get<double>(), 2);
        if (std::sqrt(d2) < best) {
          best = std::sqrt(d2);
          nearest = o;
        }
      }
      EXPECT_LT(best, 0.01) << method << " " << truth.dump();
      EXPECT_EQ(nearest["cameras"], json::array({0, 1, 2})) << method;
      EXPECT_LT(nearest["residual"].get<double>(), 0.005) << "ray gap [m]";
      EXPECT_NEAR(nearest["radius"].get<double>(), truth["radius"].get<double>(), 0.015) << method;
    }
  }
}

TEST(CliVision, DetectSaysWhichCamerasWereLeftOutAndWhatWasMerged) {
  // Three blue balls in the lit cell: the camera behind sees two of them touching in one
  // blob, which is split into its two circles (fusion's pass over merged blobs, reported as
  // "merged", is what finds a ball when no split was possible; RobustVision's crowded table
  // has one).
  const std::string d = visionDir("merged");
  {
    std::ofstream scene(d + "/scene.json");
    scene << R"({"light": [-0.6, 0.3, 0.75], "noise": 2, "blur": 0.6,
                 "spheres": [{"centre": [0.45, -0.25, 0.03], "radius": 0.03, "colour": [200, 60, 40]},
                             {"centre": [0.70, -0.25, 0.03], "radius": 0.03, "colour": [200, 60, 40]},
                             {"centre": [0.62, 0.02, 0.03], "radius": 0.03, "colour": [200, 60, 40]}]})";
  }
  ASSERT_EQ(cli("vision synth --scene " + d + "/scene.json --out " + d + "/img").code, 0);
  const CliRun r =
      cli("vision detect --background " + list(d + "/img", "-background.png") + " --frames " + list(d + "/img", "-frame.png") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  ASSERT_EQ(j["obstacles"].size(), 3u) << j.dump();
  int merged = 0, leftOut = 0;
  for (const auto& o : j["obstacles"]) {
    merged += o["merged"].get<bool>() ? 1 : 0;
    for (const auto& l : o["left_out"]) {
      ++leftOut;
      EXPECT_FALSE(l["why"].get<std::string>().empty());
      EXPECT_EQ(std::find(o["cameras"].begin(), o["cameras"].end(), l["camera"]), o["cameras"].end()) << "left out, not used";
    }
    EXPECT_EQ(o["cameras"].size() + o["left_out"].size(), 3u) << "every camera is used or said why not";
  }
  EXPECT_LE(merged, 1);
  EXPECT_GE(leftOut, 1);
  int split = 0;
  for (const auto& b : j["cameras"][1]["blobs"]) split += b["split"].get<bool>() ? 1 : 0;
  EXPECT_EQ(split, 2) << "the camera behind: " << j["cameras"][1].dump();
  const CliRun text =
      cli("vision detect --background " + list(d + "/img", "-background.png") + " --frames " + list(d + "/img", "-frame.png"));
  EXPECT_NE(text.out.find("left out: "), std::string::npos) << text.out;
}

TEST(CliVision, BadInputIsNamed) {
  const std::string d = visionDir("bad");
  {
    std::ofstream scene(d + "/scene.json");
    scene << R"({"spheres": [{"centre": [0.35, -0.3, 0.04], "radius": 0.04}]})";
    std::ofstream bad(d + "/bad.json");
    bad << R"({"spheres": [{"centre": [0.35, -0.3], "radius": 0.04}]})";
    std::ofstream neg(d + "/neg.json");
    neg << R"({"spheres": [{"centre": [0.35, -0.3, 0.1], "radius": -1}]})";
  }
  ASSERT_EQ(cli("vision synth --scene " + d + "/scene.json --out " + d + "/img").code, 0);
  struct Case {
    std::string args, expect;
  };
  const std::string bgs = list(d + "/img", "-background.png"), frames = list(d + "/img", "-frame.png");
  const std::vector<Case> cases{
      {"vision synth --scene " + d + "/bad.json --out " + d + "/x", "/spheres/0/centre: want [x, y, z] in m"},
      {"vision synth --scene " + d + "/neg.json --out " + d + "/x", "/spheres/0/radius: want a radius > 0 m"},
      {"vision synth --scene " + d + "/none.json --out " + d + "/x", "none.json: cannot be read"},
      {"vision detect --background " + bgs + " --frames " + d + "/img/rv2f-above-frame.png", "3 cameras but 1 frames"},
      {"vision detect --background " + bgs + " --frames " + d + "/img/missing.png," + frames.substr(frames.find(',') + 1),
       "missing.png: no such file"},
      {"vision detect --background " + bgs + " --frames " + frames + " --method optical-flow",
       "'optical-flow' is not scharr-diff"},
      {"vision detect --calibration /nonexistent/a.yaml,/nonexistent/b.yaml --background a,b --frames a,b",
       "/nonexistent/a.yaml: does not exist"},
      {"vision detect --background " + bgs + " --frames " + frames + " --q 0,0", "--q"},
      {"vision calibrate --images " + d + "/img --board 9by6", "'9by6' is not COLSxROWS"},
  };
  for (const auto& c : cases) {
    const CliRun r = cli(c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
  }
  // A frame of the wrong size for its camera's calibration: views through a 160x120 camera.
  {
    std::ifstream in(std::string(WB_RESOURCE_DIR) + "/cameras/rv2f-above.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    yaml.replace(yaml.find("image_width: 320"), 16, "image_width: 160");
    yaml.replace(yaml.find("image_height: 240"), 17, "image_height: 120");
    std::ofstream(d + "/small.yaml") << yaml;
  }
  ASSERT_EQ(cli("vision board --camera " + d + "/small.yaml --out " + d + "/small --views 3 --json").code, 0);
  const CliRun size = cli("vision detect --background " + bgs + " --frames " + d + "/img/rv2f-above-frame.png," + d +
                          "/small/board-00.png," + d + "/img/rv2f-right-frame.png");
  EXPECT_EQ(size.code, 2);
  EXPECT_NE(size.err.find("board-00.png is 160x120 but camera rv2f-behind is calibrated at 320x240"), std::string::npos)
      << size.err;
}

TEST(CliVision, BoardViewsCalibrateBackToTheCamera) {
  const std::string d = visionDir("calib");
  ASSERT_EQ(cli("vision board --out " + d + "/board --views 10 --json").code, 0);
  const CliRun r = cli("vision calibrate --images " + d + "/board --board 9x6 --square 0.025 --out " + d + "/cam.yaml --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  const double fx = 0.5 * 320 / std::tan(0.5 * 60 * M_PI / 180);  // the shipped rig: 60 deg at 320 px
  EXPECT_NEAR(j["fx"].get<double>(), fx, 0.02 * fx);
  EXPECT_NEAR(j["cx"].get<double>(), 160, 4);
  EXPECT_LT(j["rms_px"].get<double>(), 0.5);
  EXPECT_EQ(j["used"].size(), 10u);
  // Its pose from the table's reference points, as the shipped camera sees them.
  std::ifstream shipped(std::string(WB_RESOURCE_DIR) + "/cameras/rv2f-above.yaml");
  ASSERT_TRUE(shipped.good());
  const CliRun noPoints = cli("vision locate --camera " + d + "/cam.yaml --points " + d + "/none.json");
  EXPECT_EQ(noPoints.code, 2);
  EXPECT_NE(noPoints.err.find("none.json: cannot be read"), std::string::npos) << noPoints.err;
  {
    std::ofstream few(d + "/few.json");
    few << R"([{"world": [0, 0, 0], "pixel": [1, 2]}, {"world": [1, 0, 0], "pixel": [3, 2]}])";
  }
  const CliRun tooFew = cli("vision locate --camera " + d + "/cam.yaml --points " + d + "/few.json");
  EXPECT_EQ(tooFew.code, 2);
  EXPECT_NE(tooFew.err.find("at least 4, got 2"), std::string::npos) << tooFew.err;
}

TEST(CliVision, BenchReportsStagesPerModeAndTwoCamerasJitter) {
  const CliRun r = cli("vision bench --frames 30 --seconds 0.6 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  ASSERT_EQ(j["modes"].size(), 2u);
  EXPECT_EQ(j["modes"][0]["width"], 320);
  EXPECT_EQ(j["modes"][1]["width"], 160);
  for (const auto& m : j["modes"]) {
    for (const char* stage : {"table", "mask", "background", "change", "blobs"}) {
      EXPECT_GT(m["stage_ms"][stage]["median"].get<double>(), 0.0) << stage;
      EXPECT_GE(m["stage_ms"][stage]["p99"].get<double>(), m["stage_ms"][stage]["median"].get<double>()) << stage;
    }
    EXPECT_NEAR(m["objects_per_frame"].get<double>(), 1.0, 1e-9) << "the moving sphere, every frame";
  }
  ASSERT_EQ(j["two_cameras"].size(), 2u);
  for (const auto& c : j["two_cameras"]) {
    EXPECT_GT(c["frames"].get<int>(), 10);
    EXPECT_GT(c["interval_mean_ms"].get<double>(), 0.0);
  }
}

TEST(CliIdentify, ExciteIdentifyEveryStructureAndDriveTheSimulatedAxis) {
  const std::string d = visionDir("ident");
  ASSERT_EQ(
      cli("excite --axis 2 --signal prbs --amplitude 0.1 --bit-time 0.05 --duration 8 --out " + d + "/train.csv --json").code, 0);
  const CliRun ex = cli("excite --axis 2 --signal square --amplitude 0.15 --period 1 --duration 4 --out " + d +
                        "/check.csv --json");
  ASSERT_EQ(ex.code, 0) << ex.err;
  EXPECT_EQ(parse(ex)["columns"], json::array({"t_s", "q_cmd2_rad", "q2_rad", "qd2_rad_per_s"}));
  const std::string common = "identify --data " + d + "/train.csv --input q_cmd2_rad --output q2_rad --validation " + d +
                             "/check.csv";
  for (const char* model : {"arx", "armax", "oe", "bj", "nn"}) {
    const CliRun r = cli(common + " --model " + model + " --epochs 60 --save " + d + "/" + model + ".json --json");
    ASSERT_EQ(r.code, 0) << model << ": " << r.err;
    const json j = parse(r);
    EXPECT_GT(j["validation_fit_percent"].get<double>(), 90.0) << model;
    EXPECT_GT(j["one_step_fit_percent"].get<double>(), 90.0) << model;
    EXPECT_EQ(j["model"]["type"], model);
    if (std::string(model) != "nn") {
      EXPECT_EQ(j["model"]["A"][0], 1.0);
      EXPECT_EQ(j["model"]["nk"], 1);
      EXPECT_EQ(j["model"]["B"][0], 0.0) << "nk leading zeros";
      EXPECT_NEAR(j["model"]["dt"].get<double>(), 3.5e-3, 1e-12);
    }
  }
  const CliRun scan = cli("identify --data " + d +
                          "/train.csv --input q_cmd2_rad --output q2_rad --order-scan na=1..3,nb=1..3 --json");
  ASSERT_EQ(scan.code, 0) << scan.err;
  const json rows = parse(scan)["order_scan"];
  ASSERT_EQ(rows.size(), 9u);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_GE(rows[i]["aic"].get<double>(), rows[0]["aic"].get<double>());

  // The saved OE model drives axis 2 of the simulated robot; the run is recorded.
  const CliRun run = cli("run --preset rv2f-line --virtual-time --axis-model 2=" + d + "/oe.json --record " + d +
                         "/run.csv --json");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(parse(run)["completed"], true);
  const CliRun back = cli("identify --data " + d + "/run.csv --input q_cmd2_rad --output q2_rad --model oe --split 0.6 --json");
  ASSERT_EQ(back.code, 0) << back.err;

  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> bad{
      {"identify --data " + d + "/none.csv --input a --output b", "none.csv: cannot be read"},
      {"identify --data " + d + "/train.csv --input torque --output q2_rad", "no column 'torque'"},
      {"identify --data " + d + "/train.csv --input q_cmd2_rad --output q2_rad --model narx",
       "'narx' is not arx, armax, oe, bj or nn"},
      {"identify --data " + d + "/train.csv --input q_cmd2_rad --output q2_rad --order-scan na=3..1,nb=1..2",
       "wants 0 <= LO <= HI"},
      {"identify --data " + d + "/train.csv --input q_cmd2_rad --output q2_rad --na -1", "na = -1 is not in 0..50"},
      {"excite --axis 9 --out " + d + "/x.csv", "axis 9 is not one of the rv2f's 1..6"},
      {"excite --signal sine --out " + d + "/x.csv", "'sine' is not step, square, prbs or chirp"},
      {"run --preset rv2f-line --virtual-time --axis-model 2=" + d + "/nn.json",
       "a neural model does not drive the simulated link"},
      {"run --preset rv2f-line --virtual-time --period-ms 7.11 --axis-model 2=" + d + "/oe.json", "the link runs at 7.110000 ms"},
      {"run --preset rv2f-line --virtual-time --axis-model two=" + d + "/oe.json", "is not N=MODEL.json"},
  };
  for (const auto& c : bad) {
    const CliRun r = cli(c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
  }
}

TEST(CliIdentify, DynamicsBaseParametersMatchTheRobotFile) {
  const CliRun r = cli("identify-dynamics --robot puma560 --duration 8 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  EXPECT_EQ(j["parameters"], 60);
  EXPECT_LT(j["base_parameters"].get<int>(), 60);
  EXPECT_EQ(j["base"].size(), j["base_parameters"].get<std::size_t>());
  EXPECT_LT(j["largest_relative_error"].get<double>(), 1e-6);
  EXPECT_LT(j["validation_error_rms"].get<double>(), 1e-6);
  const CliRun noMotors = cli("identify-dynamics --robot rv2f --actuation");
  EXPECT_EQ(noMotors.code, 2);
  EXPECT_NE(noMotors.err.find("actuation needs motor data; joint J1 has none"), std::string::npos) << noMotors.err;
}

TEST(CliEncoder, GenerateThenReplayCountsFaults) {
  const std::string d = visionDir("encoder");
  const CliRun g = cli("encoder generate --out " + d +
                       "/cap.txt --duration 0.2 --drop 0.05 --corrupt 0.05 --silence 0.02 --json");
  ASSERT_EQ(g.code, 0) << g.err;
  EXPECT_EQ(parse(g)["requests"], 6 * 800);
  const CliRun r = cli("encoder replay " + d + "/cap.txt --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  ASSERT_EQ(j["axes"].size(), 6u);
  for (const auto& a : j["axes"]) {
    EXPECT_GT(a["good"].get<int>(), 650);
    EXPECT_EQ(a["good"].get<int>() + a["timed_out"].get<int>(), 800) << a.dump();
    EXPECT_GT(a["bad_checksum"].get<int>() + a["bad_frame"].get<int>(), 0);
  }
  {
    std::ofstream bad(d + "/bad.txt");
    bad << "0.1 1 > 1A\n0.2 1 < 1A ZZ\n";
  }
  const CliRun b = cli("encoder replay " + d + "/bad.txt");
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("bad.txt:2: 'ZZ' is not a hex byte"), std::string::npos) << b.err;
}

TEST(CliEncoder, LiveNamesAMissingSerialDevice) {
  const CliRun r = cli("encoder live --devices /dev/ttyNOSUCH9 --seconds 0.1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("axis 1: serial port /dev/ttyNOSUCH9: no such device"), std::string::npos) << r.err;
  const CliRun n = cli("encoder live --devices /dev/null --seconds 0.1");
  EXPECT_EQ(n.code, 2);
  EXPECT_NE(n.err.find("not a serial port"), std::string::npos) << n.err;
}

TEST(CliUrdf, ExportImportAndUseAnExportedRobot) {
  const std::string d = visionDir("urdf");
  const CliRun e = cli("robots --export stanford --urdf " + d + "/stanford.urdf --json");
  ASSERT_EQ(e.code, 0) << e.err;
  const json ej = parse(e);
  EXPECT_EQ(ej["robot"], "stanford");
  EXPECT_FALSE(ej["notes"].empty());
  const CliRun i = cli("robots --import " + d + "/stanford.urdf --json");
  ASSERT_EQ(i.code, 0) << i.err;
  const json ij = parse(i);
  EXPECT_EQ(ij["dof"], 6);
  EXPECT_EQ(ij["joints"][2]["type"], "prismatic");
  EXPECT_FALSE(ij["tool"].is_null());
  // The file is a robot like any other: the same tool pose as the original.
  const CliRun a = cli("fk --robot stanford --q 0.1,0.2,0.3,0.4,0.5,0.6 --json");
  const CliRun b = cli("fk --robot " + d + "/stanford.urdf --q 0.1,0.2,0.3,0.4,0.5,0.6 --json");
  ASSERT_EQ(b.code, 0) << b.err;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(parse(a)["position"][k].get<double>(), parse(b)["position"][k].get<double>(), 1e-12);
  // Bad input is named and writes nothing.
  {
    std::ofstream bad(d + "/bad.urdf");
    bad << "<robot name=\"x\"><link name=\"a\"/><joint name=\"j\" type=\"hinge\"><parent link=\"a\"/><child link=\"b\"/></joint><link name=\"b\"/></robot>";
  }
  const CliRun m = cli("robots --import " + d + "/bad.urdf");
  EXPECT_EQ(m.code, 2);
  EXPECT_NE(m.err.find("--import: " + d + "/bad.urdf: not a valid URDF"), std::string::npos) << m.err;
  EXPECT_EQ(cli("robots --import " + d + "/missing.urdf").code, 2);
  const CliRun u = cli("robots --export nosuch --urdf " + d + "/never.urdf");
  EXPECT_EQ(u.code, 2);
  EXPECT_NE(u.err.find("--export: nosuch: unknown robot"), std::string::npos) << u.err;
  EXPECT_FALSE(std::ifstream(d + "/never.urdf").good());
  const CliRun w = cli("robots --export rv2f");
  EXPECT_EQ(w.code, 2);
  EXPECT_NE(w.err.find("needs --urdf FILE"), std::string::npos) << w.err;
}

TEST(CliUrdf, ImportATreeChoosesTheChainAndFoldsTheHand) {
  const std::string data = WB_TEST_DATA_DIR;
  ::setenv("WB_PACKAGE_PATH", data.c_str(), 1);
  const std::string urdf = data + "/handarm_description/urdf/handarm.urdf";
  const CliRun r = cli("robots --import " + urdf + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = parse(r);
  EXPECT_EQ(j["dof"], 7);
  EXPECT_EQ(j["chain"]["base"], "world");
  EXPECT_EQ(j["chain"]["tip"], "hand_tcp");
  EXPECT_EQ(j["chain"]["flange"], "link7");
  std::set<std::string> folded;
  for (const auto& b : j["folded_branches"]) folded.insert(b["joint"].get<std::string>());
  EXPECT_EQ(folded, (std::set<std::string>{"camera_mount", "finger_joint1", "finger_joint2"}));
  EXPECT_NEAR(j["links"][7]["mass_kg"].get<double>(), 1.36, 1e-12) << "link 7 + hand + fingers";
  bool transmission = false;
  for (const auto& n : j["notes"]) transmission = transmission || n.get<std::string>().find("<transmission>") != std::string::npos;
  EXPECT_TRUE(transmission);
  // --base/--tip/--fold on the import and on any command that takes --robot.
  const CliRun c = cli("robots --import " + urdf + " --base link0 --tip link7 --fold finger_joint1=0.02 --json");
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(parse(c)["chain"]["base"], "link0");
  EXPECT_TRUE(parse(c)["tool"].is_null());
  const CliRun f = cli("fk --robot " + urdf + " --tip camera_optical_frame --q 0,0,0,0 --json");
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_EQ(parse(f)["position"].size(), 3u);
  // Wrong choices are named and change nothing.
  const CliRun u = cli("fk --robot " + urdf + " --tip nope --q 0");
  EXPECT_EQ(u.code, 2);
  EXPECT_NE(u.err.find("tip link 'nope': no such link"), std::string::npos) << u.err;
  const CliRun b = cli("robots --import " + urdf + " --base link4 --tip link2");
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("not below the base link 'link4'"), std::string::npos) << b.err;
  const CliRun n = cli("fk --robot rv2f --tip link6 --q 0,0,0,0,0,0");
  EXPECT_EQ(n.code, 2);
  EXPECT_NE(n.err.find("is not one"), std::string::npos) << n.err;
  const CliRun w = cli("fk --tip hand --q 0");
  EXPECT_EQ(w.code, 2);
  EXPECT_NE(w.err.find("give it with --robot FILE.urdf"), std::string::npos) << w.err;
  const CliRun empty = cli("fk --robot " + urdf + " --tip= --q 0");
  EXPECT_EQ(empty.code, 2);
  EXPECT_NE(empty.err.find("--tip needs a value"), std::string::npos) << empty.err;
  const CliRun v = cli("robots --import " + urdf + " --fold finger_joint1");
  EXPECT_EQ(v.code, 2);
  EXPECT_NE(v.err.find("want JOINT=VALUE"), std::string::npos) << v.err;
  ::unsetenv("WB_PACKAGE_PATH");
}

// ---- robot programs

namespace {
std::string exampleProgram() { return std::string(WB_RESOURCE_DIR) + "/programs/rv2f-pick-and-place.wbprog.json"; }
int melfaSimPort(pid_t& pid, const std::string& portFile) {
  pid = spawn({WB_MELFA_SIM, "--port", "0"}, portFile);
  for (int k = 0; k < 200 && pid > 0; ++k) {
    std::ifstream f(portFile);
    std::string l;
    if (std::getline(f, l) && l.find("127.0.0.1:") != std::string::npos) return std::atoi(l.c_str() + l.find("127.0.0.1:") + 10);
    usleep(10000);
  }
  return 0;
}
}  // namespace

TEST(CliProgram, CheckRunAndExportFollowTheContract) {
  const CliRun c = cli("program check " + exampleProgram() + " --json");
  ASSERT_EQ(c.code, 0) << c.err;
  const json cj = parse(c);
  EXPECT_TRUE(cj["ok"].get<bool>());
  EXPECT_TRUE(cj["problems"].empty());
  ASSERT_EQ(cj["steps"].size(), 12u);
  for (const auto& s : cj["steps"]) {
    EXPECT_TRUE(s.contains("index") && s.contains("move") && s.contains("estimated_s") && s["limited_by"].is_array());
  }
  const double estimated = cj["estimated_s"].get<double>();
  EXPECT_GT(estimated, 3.0);

  const CliRun r = cli("program run " + exampleProgram() + " --virtual-time --json");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const json rj = parse(r);
  EXPECT_TRUE(rj["completed"].get<bool>());
  EXPECT_EQ(rj["stop_reason"], "none");
  EXPECT_NEAR(rj["duration_s"].get<double>(), estimated, 0.01 * estimated) << "starting at the first point, no lead-in";
  EXPECT_LE(rj["max_velocity_ratio"].get<double>(), 1.0);
  EXPECT_LE(rj["max_acceleration_ratio"].get<double>(), 1.0);
  EXPECT_LE(rj["measured_max_acceleration_ratio"].get<double>(), 1.0);
  for (const auto& s : rj["steps"]) {
    EXPECT_GE(s["end_s"].get<double>(), s["start_s"].get<double>()) << s.dump();
    EXPECT_LT(s["max_command_deviation_m"].get<double>(), 1e-4) << s.dump();
    if (s.contains("reached_error_rad") && s["end_s"].get<double>() > s["start_s"].get<double>()) {
      EXPECT_LE(s["reached_error_rad"].get<double>(), 1e-6) << s.dump();
    }
  }
  const CliRun slow = cli("program run " + exampleProgram() + " --virtual-time --speed-override 0.5 --json");
  ASSERT_EQ(slow.code, 0) << slow.err;
  EXPECT_GT(parse(slow)["duration_s"].get<double>(), 1.5 * estimated);

  const std::string prg = testing::TempDir() + "wb_cli_" + std::to_string(getpid()) + ".prg";
  const CliRun e = cli("program export " + exampleProgram() + " --melfa-basic " + prg + " --json");
  ASSERT_EQ(e.code, 0) << e.err;
  const json ej = parse(e);
  EXPECT_EQ(ej["file"], prg);
  std::ifstream f(prg);
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("Mvr P1,P3,P4\r\n"), std::string::npos) << text;
  EXPECT_NE(text.find("M_Out(0)=1\r\n"), std::string::npos);
  EXPECT_NE(text.find("\r\nEnd\r\n"), std::string::npos);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), ej["lines"].get<int>());
  std::remove(prg.c_str());
}

TEST(CliProgram, BadFilesAndProblemsAreNamed) {
  const std::string dir = testing::TempDir() + "wb_cli_prog_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir + "/bad.wbprog.json") << R"({"format": "wb-program/1", "robot": "rv2f", "points": {}, "steps": [{"move": "joint", "to": "x"}]})";
    std::ofstream(dir + "/far.wbprog.json")
        << R"({"format": "wb-program/1", "robot": "rv2f", "points": {"far": {"pose": {"x": 2, "y": 0, "z": 0.3}}}, "steps": [{"move": "joint", "to": "far"}]})";
  }
  const CliRun bad = cli("program check " + dir + "/bad.wbprog.json --json");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find(dir + "/bad.wbprog.json: /steps/0/to: no point named \"x\""), std::string::npos) << bad.err;
  const CliRun far = cli("program check " + dir + "/far.wbprog.json --json");
  EXPECT_EQ(far.code, 2) << far.err;
  const json fj = parse(far);
  EXPECT_FALSE(fj["ok"].get<bool>());
  ASSERT_EQ(fj["problems"].size(), 1u);
  EXPECT_EQ(fj["problems"][0]["step"], 0);
  EXPECT_EQ(fj["problems"][0]["point"], "far");
  EXPECT_NE(fj["problems"][0]["reason"].get<std::string>().find("out of reach"), std::string::npos);
  const CliRun run = cli("program run " + dir + "/far.wbprog.json --virtual-time --json");
  EXPECT_EQ(run.code, 2);
  EXPECT_FALSE(parse(run)["completed"].get<bool>());
  EXPECT_EQ(cli("program run " + exampleProgram() + " --link melfa://127.0.0.1:9 --virtual-time").code, 2);
  EXPECT_EQ(cli("program run " + exampleProgram() + " --speed-override 0").code, 2);
  EXPECT_EQ(cli("program export " + exampleProgram() + " --melfa-basic /nonexistent/dir/x.prg").code, 2);
  std::filesystem::remove_all(dir);
}

TEST(CliRun, ProgramRunsAgainstMelfaSimToTheSamePoints) {
  const std::string portFile = testing::TempDir() + "wb_msim_prog_" + std::to_string(getpid()) + ".txt";
  pid_t pid = -1;
  const int port = melfaSimPort(pid, portFile);
  ASSERT_GT(port, 0);
  const CliRun real = cli("program run " + exampleProgram() + " --link melfa://127.0.0.1:" + std::to_string(port) + " --json");
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  std::remove(portFile.c_str());
  ASSERT_EQ(real.code, 0) << real.err << real.out;
  const CliRun sim = cli("program run " + exampleProgram() + " --virtual-time --json");
  ASSERT_EQ(sim.code, 0) << sim.err;
  const json a = parse(real), b = parse(sim);
  EXPECT_TRUE(a["completed"].get<bool>());
  ASSERT_EQ(a["final_q"].size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(a["final_q"][i].get<double>(), b["final_q"][i].get<double>(), 1e-5) << i;
  ASSERT_EQ(a["steps"].size(), b["steps"].size());
  for (std::size_t k = 0; k < a["steps"].size(); ++k)
    if (a["steps"][k].contains("reached_error_rad") && a["steps"][k]["end_s"].get<double>() > a["steps"][k]["start_s"].get<double>()) {
      EXPECT_LE(a["steps"][k]["reached_error_rad"].get<double>(), 1e-5) << k;  // float32 on the wire
    }
}

TEST(CliRecording, SummaryMatchesTheCsvAndACutIsARecording) {
  const std::string dir = testing::TempDir() + "wb_cli_rec_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string csv = dir + "/run.csv";
  const CliRun run = cli("run --preset rv2f-line --virtual-time --record " + csv + " --json");
  ASSERT_EQ(run.code, 0) << run.err;
  const CliRun sum = cli("recording summary " + csv + " --json");
  ASSERT_EQ(sum.code, 0) << sum.err;
  const json s = parse(sum);
  EXPECT_EQ(s["robot"], "rv2f");
  EXPECT_EQ(s["link"], "sim");
  EXPECT_DOUBLE_EQ(s["period_s"].get<double>(), 3.5e-3);
  EXPECT_EQ(s["cycles"], parse(run)["cycles"]);
  EXPECT_EQ(s["samples_dropped"], 0);
  EXPECT_EQ(s["malformed_rows"], 0);
  EXPECT_EQ(s["stop_reason"], "none");
  EXPECT_TRUE(s["finished"].get<bool>());
  // The same figures from the CSV, read here with nothing of the workbench's reader.
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  std::vector<std::string> names;
  {
    std::stringstream hs(line);
    for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  }
  auto col = [&](const std::string& n) { return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin()); };
  std::vector<double> mx(6, 0), sq(6, 0), wake;
  double tFirst = -1, tLast = 0;
  std::size_t rows = 0;
  while (std::getline(f, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::stod(c));
    for (int i = 0; i < 6; ++i) {
      const double e = v[col("q_ref" + std::to_string(i + 1) + "_rad")] - v[col("q" + std::to_string(i + 1) + "_rad")];
      mx[static_cast<std::size_t>(i)] = std::max(mx[static_cast<std::size_t>(i)], std::abs(e));
      sq[static_cast<std::size_t>(i)] += e * e;
    }
    wake.push_back(v[col("wake_latency_us")] * 1e-6);
    if (tFirst < 0) tFirst = v[col("t_s")];
    tLast = v[col("t_s")];
    ++rows;
  }
  ASSERT_GT(rows, 100u);
  EXPECT_EQ(s["samples"], rows);
  EXPECT_NEAR(s["duration_s"].get<double>(), tLast - tFirst, 1e-12);
  ASSERT_EQ(s["max_tracking_error_rad"].size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(s["max_tracking_error_rad"][i].get<double>(), mx[i], 1e-15) << i;
    EXPECT_NEAR(s["rms_tracking_error_rad"][i].get<double>(), std::sqrt(sq[i] / static_cast<double>(rows)), 1e-15) << i;
  }
  EXPECT_GT(*std::max_element(mx.begin(), mx.end()), 1e-5) << "a run tracks with some error";
  // Virtual time has no wake latency (every row 0): the count is what can be checked here;
  // the percentiles of real values are test_recording's.
  EXPECT_EQ(s["wake_latency_s"]["count"], wake.size());
  EXPECT_EQ(s["compute_s"]["count"], wake.size());
  // Text for a person, with units.
  const CliRun text = cli("recording summary " + csv);
  EXPECT_EQ(text.code, 0);
  EXPECT_NE(text.out.find("tracking error max [mrad]"), std::string::npos) << text.out;

  // A cut: the rows of the window, as a recording the summary reads.
  const CliRun cut = cli("recording cut " + csv + " --from 0.5 --to 1.0 --out " + dir + "/part.csv --json");
  ASSERT_EQ(cut.code, 0) << cut.err;
  const json c = parse(cut);
  const CliRun partSum = cli("recording summary " + dir + "/part.csv --json");
  ASSERT_EQ(partSum.code, 0) << partSum.err;
  const json p = parse(partSum);
  EXPECT_EQ(p["samples"], c["rows"]);
  EXPECT_EQ(p["cycles"], c["rows"]);
  EXPECT_NEAR(p["duration_s"].get<double>(), 0.5, 3.5e-3 + 1e-9);
  EXPECT_EQ(p["robot"], "rv2f");

  // Refusals name the file and change nothing.
  const CliRun missing = cli("recording summary " + dir + "/none.csv --json");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(parse(missing)["error"].get<std::string>().find(dir + "/none.csv: cannot open the recording"), std::string::npos);
  const CliRun backwards = cli("recording cut " + csv + " --from 2 --to 1 --out " + dir + "/never.csv");
  EXPECT_EQ(backwards.code, 2);
  EXPECT_NE(backwards.err.find("must run forwards"), std::string::npos) << backwards.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/never.csv"));
  std::filesystem::remove_all(dir);
}
