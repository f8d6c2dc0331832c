// SPDX-License-Identifier: Apache-2.0
#include "DynamicsCommands.hpp"

#include <iomanip>
#include <memory>
#include <sstream>

#include "dynamics/Actuation.hpp"
#include "dynamics/EulerLagrange.hpp"
#include "dynamics/ForwardDynamics.hpp"
#include "dynamics/MassMatrix.hpp"
#include "dynamics/NewtonEuler.hpp"
#include "sim/IntegratorComparison.hpp"

namespace wb::cli {
namespace {

using Eigen::VectorXd;
using nlohmann::json;

struct Args {
  std::string robot = "rv2f";
  std::string q, qd, qdd, tau, gravity;
  bool motors = false, friction = false;
  double horizon = 4.0, step = 0.01, referenceStep = 0.001;
};

struct Setup {
  model::RobotModel m;
  dynamics::DynamicsOptions opt;
};

Setup setup(const Args& a) {
  Setup s{loadRobotOrThrow(a.robot), {}};
  if (!a.gravity.empty()) {
    const VectorXd g = parseList(a.gravity, "--gravity");
    if (g.size() != 3) throw UsageError("--gravity: expected gx,gy,gz (3 values), got " + std::to_string(g.size()));
    s.m.gravity = g;
  }
  s.opt.motors = a.motors;
  s.opt.friction = a.friction;
  if ((a.motors || a.friction) &&
      std::none_of(s.m.joints.begin(), s.m.joints.end(), [](const model::Joint& j) { return j.motor.has_value(); }))
    throw UsageError("--with-motors/--with-friction: robot " + s.m.name + " has no motor data");
  return s;
}

VectorXd jointsOrZero(const model::RobotModel& m, const std::string& text, const std::string& what) {
  return text.empty() ? VectorXd::Zero(m.dof()) : parseJoints(m, text, what);
}

std::string fmt(const VectorXd& v) {
  std::ostringstream os;
  os << std::setprecision(6);
  for (int i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  return os.str();
}

void runDynamics(const Output& out, const Args& a) {
  Setup s = setup(a);
  const model::RobotModel& m = s.m;
  const VectorXd q = parseJoints(m, a.q, "--q"), qd = jointsOrZero(m, a.qd, "--qd"), qdd = jointsOrZero(m, a.qdd, "--qdd");
  const int n = m.dof();
  dynamics::DynamicsWorkspace ws(m);
  VectorXd tau(n), g(n), c(n), fr = VectorXd::Zero(n);
  Eigen::MatrixXd D(n, n), C(n, n);
  dynamics::inverseDynamicsFull(m, q, qd, qdd, s.opt, ws, tau);
  dynamics::massMatrix(m, q, ws, D);
  if (s.opt.motors) dynamics::addReflectedInertia(m, D);
  dynamics::gravityTorque(m, q, ws, g);
  dynamics::coriolisMatrix(m, q, qd, ws, C);
  c = C * qd;
  if (s.opt.motors || s.opt.friction) dynamics::dissipativeTorque(m, qd, s.opt, fr);
  json j{{"robot", m.name},
         {"tau", vectorToJson(tau)},
         {"M", matrixToJson(D)},
         {"g", vectorToJson(g)},
         {"C", matrixToJson(C)},
         {"c", vectorToJson(c)},
         {"friction", vectorToJson(fr)},
         {"gravity", vectorToJson(m.gravity)},
         {"with_motors", s.opt.motors},
         {"with_friction", s.opt.friction},
         {"warnings", limitWarnings(m, q)}};
  std::ostringstream text;
  text << "tau [N m | N] = " << fmt(tau) << "\ng(q)          = " << fmt(g) << "\nC(q,qd) qd    = " << fmt(c) << "\nM(q) =\n"
       << std::setprecision(6) << D << "\n";
  emit(out, j, text.str());
}

void runFd(const Output& out, const Args& a) {
  Setup s = setup(a);
  const model::RobotModel& m = s.m;
  const VectorXd q = parseJoints(m, a.q, "--q"), qd = jointsOrZero(m, a.qd, "--qd");
  const VectorXd tau = parseJoints(m, a.tau, "--tau");
  dynamics::DynamicsWorkspace ws(m);
  VectorXd qdd(m.dof());
  if (!dynamics::forwardDynamics(m, q, qd, tau, s.opt, ws, qdd))
    throw UsageError("the inertia matrix of " + m.name + " is not positive definite at this q");
  emit(out, json{{"robot", m.name}, {"qdd", vectorToJson(qdd)}, {"warnings", limitWarnings(m, q)}},
       "qdd [rad/s^2 | m/s^2] = " + fmt(qdd) + "\n");
}

void runIntegrators(const Output& out, const Args& a) {
  const model::RobotModel m = loadRobotOrThrow(a.robot);
  sim::IntegratorComparison r;
  try {
    r = sim::compareIntegrators(m, a.horizon, a.step, a.referenceStep);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--horizon/--step/--reference-step: ") + e.what());
  }
  json runs = json::array();
  std::ostringstream text;
  text << "free motion of " << m.name << " over " << r.horizon << " s, step " << r.step << " s, against ode5 at "
       << r.referenceStep << " s\n"
       << std::left << std::setw(8) << "method" << std::setw(14) << "max error" << std::setw(14) << "rms error" << std::setw(14)
       << "evaluations"
       << "seconds\n";
  for (const auto& run : r.runs) {
    runs.push_back({{"method", sim::methodName(run.method)},
                    {"max_error", run.maxError},
                    {"rms_error", run.rmsError},
                    {"evaluations", run.evaluations},
                    {"seconds", run.seconds}});
    text << std::setw(8) << sim::methodName(run.method) << std::setw(14) << run.maxError << std::setw(14) << run.rmsError
         << std::setw(14) << run.evaluations << run.seconds << "\n";
  }
  emit(out,
       json{{"robot", m.name},
            {"horizon", r.horizon},
            {"step", r.step},
            {"reference", {{"method", "ode5"}, {"step", r.referenceStep}}},
            {"methods", runs}},
       text.str());
}

}  // namespace

void addDynamicsCommands(CLI::App& app, const Output& out, std::function<void()>& action) {
  auto args = std::make_shared<Args>();
  const std::string robotHelp = "shipped robot name (see 'robots') or path to a robot .json file";
  auto common = [&](CLI::App* c) {
    c->add_option("--robot", args->robot, robotHelp)->capture_default_str();
    c->add_option("--q", args->q, "joint positions q1,...,qn [rad, m]")->required();
    c->add_option("--qd", args->qd, "joint velocities [rad/s, m/s] (default 0)");
    c->add_option("--gravity", args->gravity, "gravity gx,gy,gz in the base frame [m/s^2] (default: the robot file's)");
    c->add_flag("--with-motors", args->motors, "add reflected rotor inertia and motor damping");
    c->add_flag("--with-friction", args->friction, "add viscous and Coulomb friction");
  };
  auto* dyn = app.add_subcommand("dynamics", "Inverse dynamics tau, inertia M, gravity g, Coriolis C and c = C qd");
  common(dyn);
  dyn->add_option("--qdd", args->qdd, "joint accelerations [rad/s^2, m/s^2] (default 0)");
  dyn->callback([&out, &action, args] { action = [&out, args] { runDynamics(out, *args); }; });

  auto* fd = app.add_subcommand("fd", "Forward dynamics: joint accelerations for joint torques");
  common(fd);
  fd->add_option("--tau", args->tau, "joint torques / forces [N m, N]")->required();
  fd->callback([&out, &action, args] { action = [&out, args] { runFd(out, *args); }; });

  auto* integ = app.add_subcommand("integrators", "Compare euler, ode3, ode4, ode5 on a free motion against ode5 at a fine step");
  integ->add_option("--robot", args->robot, robotHelp)->default_val("stanford");
  integ->add_option("--horizon", args->horizon, "simulated time [s]")->capture_default_str();
  integ->add_option("--step", args->step, "step of the compared methods [s]")->capture_default_str();
  integ->add_option("--reference-step", args->referenceStep, "step of the ode5 reference [s]")->capture_default_str();
  integ->callback([&out, &action, args] { action = [&out, args] { runIntegrators(out, *args); }; });
}

}  // namespace wb::cli
