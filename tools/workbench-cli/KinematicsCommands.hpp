// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <CLI/CLI.hpp>
#include <functional>

#include "CliSupport.hpp"

namespace wb::cli {

/// Adds robots, fk, jacobian and ik. The chosen command's action is stored in `action`.
void addKinematicsCommands(CLI::App& app, const Output& out, std::function<void()>& action);

}  // namespace wb::cli
