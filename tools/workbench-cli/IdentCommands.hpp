// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <CLI/CLI.hpp>
#include <functional>

#include "CliSupport.hpp"
#include "link/AxisResponse.hpp"

namespace wb::cli {

/// Adds identify, identify-dynamics and excite.
void addIdentCommands(CLI::App& app, const Output& out, std::function<void()>& action);

/// "N=MODEL.json" -> the model as simulated axis N (1-based in the text). Throws UsageError
/// naming `option`, the file and what is wrong.
link::AxisResponse loadAxisModel(const std::string& spec, const std::string& option);

}  // namespace wb::cli
