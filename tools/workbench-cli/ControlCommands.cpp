#include "ControlCommands.hpp"

#include <fstream>
#include <iomanip>
#include <sstream>

#include "control/ControllerComparison.hpp"
#include "control/Gains.hpp"
#include "nmpc/ObstacleExperiment.hpp"
#include "record/CsvRecorder.hpp"

namespace wb::cli {
namespace {

using nlohmann::json;

struct ExperimentArgs {
  std::string name, robot, csv;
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
    << "RMS err [rad]" << std::setw(17) << "final err [rad]" << std::setw(17) << "RMS torque [Nm]" << "\n";
  for (const auto& e : c.entries) {
    const auto& r = e.result;
    rows.push_back({{"name", e.name}, {"max_error_rad", r.maxError}, {"rms_error_rad", r.rmsError},
                    {"final_error_rad", r.finalError}, {"rms_torque_nm", r.rmsTorque}, {"healthy", r.healthy}});
    t << std::left << std::setw(22) << e.name << std::right << std::scientific << std::setprecision(2) << std::setw(14)
      << r.maxError << std::setw(14) << r.rmsError << std::setw(17) << r.finalError << std::setw(17) << r.rmsTorque
      << (r.healthy ? "" : "  (plant failed)") << "\n";
  }
  json j = {{"experiment", "controllers"}, {"robot", m.name}, {"plant", c.plant}, {"duration_s", c.duration},
            {"bandwidth_rad_s", a.bandwidth}, {"dt_s", a.dt}, {"start", vectorToJson(c.start)},
            {"target", vectorToJson(c.target)}, {"controllers", rows}};
  if (!a.csv.empty()) j["csv"] = a.csv;
  emit(out, j, t.str());
}

void runNmpcObstacles(const Output& out, const ExperimentArgs& a) {
  if (!a.robot.empty() && a.robot != "rv2f") throw UsageError("nmpc-obstacles runs on the rv2f (the thesis's experiment)");
  const nmpc::ObstacleExperimentResult r = nmpc::runObstacleExperiment();
  if (!a.csv.empty()) {  // the recorder's format (and its JSON sidecar)
    record::CsvRecorder rec;
    std::string err;
    if (!rec.open(a.csv, {"rv2f", "sim (virtual time)", "nmpc-powell", 3.5e-3, 6}, err)) throw UsageError("--csv: " + err);
    for (const auto& s : r.samples) rec.write(s);
    rec.close();
  }
  json obstacles = json::array();
  for (std::size_t b = 0; b < r.obstacles.size(); ++b)
    obstacles.push_back({{"centre_rad", vectorToJson(r.obstacles[b].centre)},
                         {"half_size_rad", vectorToJson(r.obstacles[b].halfSize)},
                         {"min_distance_rad", r.minDistance[b]},
                         {"entered", r.minDistance[b] <= 0}});
  json j = {{"experiment", "nmpc-obstacles"}, {"robot", "rv2f"}, {"solver", "powell (thesis mode)"},
            {"cycles", r.samples.size()}, {"max_tracking_error_rad", r.maxTrackingError},
            {"final_error_rad", r.finalError}, {"max_joint2_deviation_rad", r.maxDeviation},
            {"max_penalty_evaluations_per_step", r.evaluationsMax}, {"stopped", r.stopped}, {"obstacles", obstacles}};
  if (!a.csv.empty()) j["csv"] = a.csv;
  std::ostringstream t;
  t << "nmpc-obstacles (rv2f, Powell thesis mode, " << r.samples.size() << " cycles of 3.5 ms)\n"
    << "  min distance to obstacle 1 " << r.minDistance[0] << " rad, obstacle 2 " << r.minDistance[1]
    << " rad (> 0: never entered)\n  largest detour in joint 2 " << r.maxDeviation << " rad, final error "
    << r.finalError << " rad, up to " << r.evaluationsMax << " penalty evaluations per step\n";
  emit(out, j, t.str());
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
      "joint-space boxes, NMPC in the thesis's Powell mode on the engine in virtual time.");
  ex->add_option("name", a->name, "experiment: controllers or nmpc-obstacles")->required();
  ex->add_option("--robot", a->robot, "robot name or file (default puma560)");
  ex->add_option("--bandwidth", a->bandwidth, "closed-loop natural frequency of every controller [rad/s]")
      ->capture_default_str()->check(CLI::Range(0.5, 500.0));
  ex->add_option("--dt", a->dt, "control period [s]")->capture_default_str()->check(CLI::Range(1e-5, 0.05));
  ex->add_option("--csv", a->csv, "write every run's q, q_ref and tau (every 10th step)");
  ex->callback([&out, &action, a] {
    action = [&out, a] {
      if (a->name == "controllers") runControllers(out, *a);
      else if (a->name == "nmpc-obstacles") runNmpcObstacles(out, *a);
      else throw UsageError("unknown experiment '" + a->name + "' (controllers, nmpc-obstacles)");
    };
  });
}

}  // namespace wb::cli
