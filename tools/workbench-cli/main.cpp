// workbench-cli: the headless face of the Tracking Workbench (JSON out with --json).
#include <CLI/CLI.hpp>
#include <cstring>
#include <iostream>

#include "CliSupport.hpp"
#include "ControlCommands.hpp"
#include "EncoderCommands.hpp"
#include "IdentCommands.hpp"
#include "VisionCommands.hpp"
#include "DynamicsCommands.hpp"
#include "EngineCommands.hpp"
#include "KinematicsCommands.hpp"
#include "TrajectoryCommands.hpp"

int main(int argc, char** argv) {
  wb::cli::Output out;
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--json") == 0) out.json = true;
  auto fail = [&](const std::string& msg) {
    std::cerr << "workbench-cli: " << msg << "\n";
    if (out.json) std::cout << nlohmann::json{{"error", msg}}.dump() << "\n";
    return 2;
  };

  CLI::App app{"Tracking Workbench command line: robot models, kinematics, dynamics, trajectories and the real-time engine, headless.\n"
               "Angles in rad, lengths in m. Errors go to stderr with exit code 2.",
               "workbench-cli"};
  app.set_version_flag("--version", "workbench-cli 0.1.0");
  app.add_flag("--json", out.json, "machine-readable JSON on stdout (errors as {\"error\": ...})");
  app.fallthrough();
  app.require_subcommand(1);
  std::function<void()> action;
  wb::cli::addKinematicsCommands(app, out, action);
  wb::cli::addDynamicsCommands(app, out, action);
  wb::cli::addTrajectoryCommands(app, out, action);
  wb::cli::addEngineCommands(app, out, action);
  wb::cli::addControlCommands(app, out, action);
  wb::cli::addIdentCommands(app, out, action);
  wb::cli::addEncoderCommands(app, out, action);
  wb::cli::addVisionCommands(app, out, action);
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const auto* sub : app.get_subcommands({})) known |= sub->get_name() == argv[1];
    if (!known) return fail(std::string("unknown command '") + argv[1] + "' (robots, fk, jacobian, ik, dynamics, fd, integrators, trajectory, run, jitter, experiment; see --help)");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(std::string(e.what()) + " (see --help)");
  }
  try {
    if (action) action();
    return 0;
  } catch (const wb::cli::UsageError& e) {
    return fail(e.what());
  } catch (const wb::cli::RunStopped& e) {
    std::cerr << "workbench-cli: " << e.what() << "\n";
    return wb::cli::kExitStopped;
  } catch (const std::exception& e) {
    return fail(std::string("internal error: ") + e.what());
  }
}
