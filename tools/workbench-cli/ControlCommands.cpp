// SPDX-License-Identifier: Apache-2.0
#include "ControlCommands.hpp"

#include <fstream>
#include <iomanip>
#include <sstream>

#include "control/ControllerComparison.hpp"
#include "control/Gains.hpp"
#include "nmpc/HorizonExperiment.hpp"
#include "nmpc/ObstacleExperiment.hpp"
#include "record/CsvRecorder.hpp"

namespace wb::cli {
namespace {

using nlohmann::json;

struct ExperimentArgs {
  std::string name, robot, csv;
  std::string solver = "both", horizon = "none", obstacles = "boxes", boxTerm = "compact";
  double bandwidth = 25, dt = 1e-3;
};

void writeCsv(const std::string& path, const control::Comparison& c) {
  std::ofstream f(path);
  if (!f) throw UsageError("--csv: cannot write " + path);
  const int n = static_cast<int>(c.start.size());
  f << "controller,t_s";
  for (int i = 1; i <= n; ++i) f << ",q" << i << "_rad";
  for (int i = 1; i <= n; ++i) f << ",q_ref" << i << "_rad";
  for (int i = 1; i <= n; ++i) f << ",tau" << i << "_nm";
  f << "\n" << std::setprecision(10);
  for (const auto& e : c.entries)
    for (std::size_t k = 0; k < e.result.t.size(); ++k) {
      f << e.name << "," << e.result.t[k];
      for (int i = 0; i < n; ++i) f << "," << e.result.q[k][i];
      for (int i = 0; i < n; ++i) f << "," << e.result.qRef[k][i];
      for (int i = 0; i < n; ++i) f << "," << e.result.tau[k][i];
      f << "\n";
    }
}

void runControllers(const Output& out, const ExperimentArgs& a) {
  const model::RobotModel m = loadRobotOrThrow(a.robot.empty() ? "puma560" : a.robot);
  control::ComparisonOptions o;
  o.bandwidth = a.bandwidth;
  o.dt = a.dt;
  control::Comparison c;
  try {
    c = control::compareControllers(m, o);
  } catch (const control::GainError& e) {
    throw UsageError(e.what());
  }
  if (!a.csv.empty()) writeCsv(a.csv, c);
  json rows = json::array();
  std::ostringstream t;
  t << "controllers on " << m.name << " (" << c.plant << " plant), joint sweep of " << std::fixed << std::setprecision(2)
    << c.duration << " s, wn " << a.bandwidth << " rad/s, dt " << a.dt * 1e3 << " ms\n";
  t << std::left << std::setw(22) << "controller" << std::right << std::setw(14) << "max err [rad]" << std::setw(14)
    << "RMS err [rad]" << std::setw(17) << "final err [rad]" << std::setw(17) << "RMS torque [Nm]"
    << "\n";
  for (const auto& e : c.entries) {
    const auto& r = e.result;
    // A diverged run has no final error: null in JSON, the time it blew up instead.
    rows.push_back({{"name", e.name},
                    {"max_error_rad", r.maxError},
                    {"rms_error_rad", r.rmsError},
                    {"final_error_rad", r.diverged ? json(nullptr) : json(r.finalError)},
                    {"rms_torque_nm", r.rmsTorque},
                    {"healthy", r.healthy},
                    {"diverged_at_s", r.diverged ? json(r.divergedAt) : json(nullptr)}});
    t << std::left << std::setw(22) << e.name << std::right << std::scientific << std::setprecision(2) << std::setw(14)
      << r.maxError << std::setw(14) << r.rmsError << std::setw(17);
    if (r.diverged) t << "-";
    else t << r.finalError;
    t << std::setw(17) << r.rmsTorque;
    if (r.diverged) t << std::fixed << std::setprecision(3) << "  (diverged at t = " << r.divergedAt << " s: unstable loop)";
    else if (!r.healthy) t << "  (plant failed)";
    t << "\n";
  }
  json j = {{"experiment", "controllers"},
            {"robot", m.name},
            {"plant", c.plant},
            {"duration_s", c.duration},
            {"bandwidth_rad_s", a.bandwidth},
            {"dt_s", a.dt},
            {"start", vectorToJson(c.start)},
            {"target", vectorToJson(c.target)},
            {"controllers", rows}};
  if (!a.csv.empty()) j["csv"] = a.csv;
  emit(out, j, t.str());
}

std::vector<nmpc::Solver> solversOf(const std::string& name) {
  if (name == "both") return {nmpc::Solver::Powell, nmpc::Solver::LevenbergMarquardt};
  if (name == "all") return {nmpc::Solver::Powell, nmpc::Solver::LevenbergMarquardt, nmpc::Solver::Ddp};
  nmpc::Solver s;
  if (!nmpc::parseSolver(name, s)) throw UsageError("--solver: '" + name + "' is not powell, lm, ddp, both or all");
  return {s};
}

json stepTimesJson(const util::Percentiles& s) {
  return {{"p50", s.p50 * 1e6}, {"p99", s.p99 * 1e6}, {"p99_9", s.p999 * 1e6}, {"max", s.max * 1e6}};
}

/// FILE.csv -> FILE-powell.csv when several runs share one --csv.
std::string csvFor(const std::string& path, const char* solver, bool several) {
  if (!several) return path;
  const auto dot = path.rfind('.');
  const auto slash = path.rfind('/');
  const bool ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return ext ? path.substr(0, dot) + "-" + solver + path.substr(dot) : path + "-" + solver;
}

void runNmpcObstacles(const Output& out, const ExperimentArgs& a) {
  if (!a.robot.empty() && a.robot != "rv2f") throw UsageError("nmpc-obstacles runs on the rv2f (the thesis's experiment)");
  nmpc::ObstacleExperimentOptions o;
  if (!nmpc::Horizon::parsePreset(a.horizon, o.horizon))
    throw UsageError("--horizon: '" + a.horizon + "' is not none, 20ms, 90ms or 100ms");
  if (a.obstacles == "boxes") o.obstacles = nmpc::ObstacleKind::JointBoxes;
  else if (a.obstacles == "spheres") o.obstacles = nmpc::ObstacleKind::Spheres;
  else throw UsageError("--obstacles: '" + a.obstacles + "' is not boxes or spheres");
  if (a.boxTerm == "compact") o.boxTerm = nmpc::BoxTerm::Compact;
  else if (a.boxTerm == "thesis") o.boxTerm = nmpc::BoxTerm::Thesis;
  else throw UsageError("--box-term: '" + a.boxTerm + "' is not compact or thesis");
  const auto solvers = solversOf(a.solver);
  json runs = json::array();
  std::ostringstream t;
  t << "nmpc-obstacles (rv2f, " << a.obstacles << (a.obstacles == "boxes" ? " (" + a.boxTerm + " term)" : std::string())
    << ", horizon " << a.horizon << ", cycles of 3.5 ms)\n"
    << std::left << std::setw(8) << "solver" << std::right << std::setw(11) << "max err" << std::setw(11) << "RMS err"
    << std::setw(11) << "final err" << std::setw(14) << "min dist 1" << std::setw(14) << "min dist 2" << std::setw(8) << "evals"
    << std::setw(30) << "step p50/p99/p99.9/max [us]"
    << "\n";
  const std::string unit = a.obstacles == "boxes" ? "rad" : "m";
  for (nmpc::Solver s : solvers) {
    o.solver = s;
    const nmpc::ObstacleExperimentResult r = nmpc::runObstacleExperiment(o);
    std::string csv;
    if (!a.csv.empty()) {  // the recorder's format (and its JSON sidecar)
      csv = csvFor(a.csv, nmpc::solverName(s), solvers.size() > 1);
      record::CsvRecorder rec;
      std::string err;
      const std::string controller = std::string("nmpc-") + nmpc::solverName(s);
      if (!rec.open(csv, {"rv2f", "sim (virtual time)", controller, o.period, 6}, err)) throw UsageError("--csv: " + err);
      for (const auto& sample : r.samples) rec.write(sample);
      rec.close();
    }
    json obstacles = json::array();
    for (std::size_t b = 0; b < r.boxes.size(); ++b)
      obstacles.push_back({{"centre_rad", vectorToJson(r.boxes[b].centre)},
                           {"half_size_rad", vectorToJson(r.boxes[b].halfSize)},
                           {"min_distance_rad", r.minDistance[b]},
                           {"min_distance_at_s", r.minDistanceAt[b]},
                           {"entered", r.minDistance[b] <= 0}});
    for (std::size_t b = 0; b < r.spheres.size(); ++b)
      obstacles.push_back({{"centre_m", {r.spheres[b].centre.x(), r.spheres[b].centre.y(), r.spheres[b].centre.z()}},
                           {"radius_m", r.spheres[b].radius},
                           {"min_clearance_m", r.minDistance[b]},
                           {"min_clearance_at_s", r.minDistanceAt[b]},
                           {"entered", r.minDistance[b] <= 0}});
    json run = {{"solver", nmpc::solverName(s)},
                {"cycles", r.samples.size()},
                {"max_tracking_error_rad", r.maxTrackingError},
                {"rms_tracking_error_rad", r.rmsTrackingError},
                {"final_error_rad", r.finalError},
                {"end_s", r.arrivalTime},
                {"max_joint2_deviation_rad", r.maxDeviation},
                {"max_evaluations_per_step", r.evaluationsMax},
                {"step_time_us", stepTimesJson(r.stepTimes)},
                {"stopped", r.stopped},
                {"obstacles", obstacles}};
    if (!csv.empty()) run["csv"] = csv;
    runs.push_back(run);
    t << std::left << std::setw(8) << nmpc::solverName(s) << std::right << std::fixed << std::setprecision(4) << std::setw(11)
      << r.maxTrackingError << std::setw(11) << r.rmsTrackingError << std::setw(11) << r.finalError << std::setw(10)
      << r.minDistance[0] << " " << unit << std::setw(10) << r.minDistance[1] << " " << unit << std::setw(8) << r.evaluationsMax
      << std::setprecision(0) << std::setw(12) << r.stepTimes.p50 * 1e6 << "/" << r.stepTimes.p99 * 1e6 << "/"
      << r.stepTimes.p999 * 1e6 << "/" << r.stepTimes.max * 1e6 << "\n";
  }
  t << "errors in rad; min dist > 0: never entered; step times are wall time on this machine\n";
  json j = {{"experiment", "nmpc-obstacles"}, {"robot", "rv2f"},      {"horizon", a.horizon},
            {"obstacle_kind", a.obstacles},   {"period_s", o.period}, {"runs", runs}};
  if (a.obstacles == "boxes") j["box_term"] = a.boxTerm;
  emit(out, j, t.str());
}

void runNmpcHorizons(const Output& out, const ExperimentArgs& a) {
  nmpc::HorizonExperimentOptions o;
  const auto solvers = solversOf(a.solver == "both" || a.solver == "all" ? "powell" : a.solver);
  o.solver = solvers.front();
  std::vector<std::string> robots = {"twolink", "stanford"};
  if (!a.robot.empty()) robots = {a.robot};
  std::vector<nmpc::HorizonRun> runs;
  try {
    runs = nmpc::runHorizonExperiment(o, robots);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  json rows = json::array();
  std::ostringstream t;
  t << "nmpc-horizons (" << nmpc::solverName(o.solver) << ", rigid plant, control every " << o.dt * 1e3 << " ms)\n"
    << std::left << std::setw(10) << "robot" << std::setw(8) << "horizon" << std::right << std::setw(15) << "max err [rad]"
    << std::setw(15) << "RMS err [rad]" << std::setw(17) << "early max [rad]" << std::setw(15) << "max tool [m]" << std::setw(15)
    << "RMS tool [m]" << std::setw(24) << "mean tool x/y/z [mm]"
    << "\n";
  for (const auto& r : runs) {
    rows.push_back({{"robot", r.robot},
                    {"horizon", r.preset},
                    {"horizon_s", r.horizon.length},
                    {"step_s", r.horizon.step},
                    {"max_error_rad", r.result.maxError},
                    {"rms_error_rad", r.result.rmsError},
                    {"final_error_rad", r.result.diverged ? json(nullptr) : json(r.result.finalError)},
                    {"early_max_error_rad", r.earlyMaxError},
                    {"max_tool_error_m", r.maxToolError},
                    {"rms_tool_error_m", r.rmsToolError},
                    {"mean_tool_error_m", {r.meanToolError.x(), r.meanToolError.y(), r.meanToolError.z()}},
                    {"max_evaluations_per_step", r.evaluationsMax},
                    {"step_time_us", stepTimesJson(r.stepTimes)},
                    {"healthy", r.result.healthy}});
    t << std::left << std::setw(10) << r.robot << std::setw(8) << r.preset << std::right << std::scientific
      << std::setprecision(2) << std::setw(15) << r.result.maxError << std::setw(15) << r.result.rmsError << std::setw(17)
      << r.earlyMaxError << std::setw(15) << r.maxToolError << std::setw(15) << r.rmsToolError << std::fixed
      << std::setprecision(2) << std::setw(10) << r.meanToolError.x() * 1e3 << "/" << r.meanToolError.y() * 1e3 << "/"
      << r.meanToolError.z() * 1e3 << "\n";
  }
  emit(out, {{"experiment", "nmpc-horizons"}, {"solver", nmpc::solverName(o.solver)}, {"dt_s", o.dt}, {"runs", rows}}, t.str());
}

}  // namespace

void addControlCommands(CLI::App& app, const Output& out, std::function<void()>& action) {
  auto a = std::make_shared<ExperimentArgs>();
  CLI::App* ex = app.add_subcommand(
      "experiment",
      "Run a deterministic experiment in virtual time. controllers: every tracking controller (PD, PID,\n"
      "PD+gravity, feedforward, computed torque PD and PID, LQR, adaptive, PD + neural network) on one joint sweep from the ready pose,\n"
      "on a plant with motors and friction when the robot file has motor data (default robot puma560).\n"
      "nmpc-obstacles: the thesis's RV-2F run, joint 1 0 -> pi/2 in 1.5 s and joint 2 0 -> pi/15 past two\n"
      "obstacles (joint-space boxes or Cartesian spheres), NMPC on the engine in virtual time, per solver.\n"
      "nmpc-horizons: the NMPC on the two-link mechanism and the Stanford arm (or --robot), horizon 20 ms in\n"
      "5 ms steps against 90 ms in 30 ms steps. --solver ddp runs the full-horizon MPC (N decisions over the horizon,\n"
      "solved by DDP; without a horizon 20 steps of 5 ms).");
  ex->add_option("name", a->name, "experiment: controllers, nmpc-obstacles or nmpc-horizons")->required();
  ex->add_option("--solver", a->solver, "NMPC solver: powell (thesis mode), lm (Levenberg-Marquardt), ddp (full-horizon MPC), "
                 "both (powell and lm) or all")
      ->capture_default_str();
  ex->add_option("--horizon", a->horizon, "nmpc-obstacles prediction horizon: none (appendix D; ddp: 20 steps of 5 ms), 20ms, 90ms or "
                 "100ms (20 steps of 5 ms)")
      ->capture_default_str();
  ex->add_option("--obstacles", a->obstacles, "nmpc-obstacles obstacles: boxes (joint space) or spheres (Cartesian)")
      ->capture_default_str();
  ex->add_option("--box-term", a->boxTerm,
                 "nmpc-obstacles box term: compact (zero beyond a clearance margin; the arm returns to the path) "
                 "or thesis (appendix D's atan product)")
      ->capture_default_str();
  ex->add_option("--robot", a->robot, "robot name or file (default puma560)");
  ex->add_option("--bandwidth", a->bandwidth, "closed-loop natural frequency of every controller [rad/s]")
      ->capture_default_str()
      ->check(CLI::Range(0.5, 500.0));
  ex->add_option("--dt", a->dt, "control period [s]")->capture_default_str()->check(CLI::Range(1e-5, 0.05));
  ex->add_option("--csv", a->csv, "write every run's q, q_ref and tau (every 10th step)");
  ex->callback([&out, &action, a] {
    action = [&out, a] {
      if (a->name == "controllers") runControllers(out, *a);
      else if (a->name == "nmpc-obstacles") runNmpcObstacles(out, *a);
      else if (a->name == "nmpc-horizons") runNmpcHorizons(out, *a);
      else throw UsageError("unknown experiment '" + a->name + "' (controllers, nmpc-obstacles, nmpc-horizons)");
    };
  });
}

}  // namespace wb::cli
