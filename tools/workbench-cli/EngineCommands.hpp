// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <CLI/CLI.hpp>
#include <functional>

#include "CliSupport.hpp"

namespace wb::cli {

/// Adds run (the engine on a link) and jitter (the engine's timing against the bare loop).
void addEngineCommands(CLI::App& app, const Output& out, std::function<void()>& action);

/// Exit code of a run the engine ended with a safety stop (the reason is in the output).
constexpr int kExitStopped = 3;

/// Thrown after the summary was printed when the run ended in a stop.
struct RunStopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace wb::cli
