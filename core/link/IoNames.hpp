// SPDX-License-Identifier: Apache-2.0
#pragma once
// Names of a controller's I/O bits, from a JSON file:
//   {"inputs": {"0": "servo on", ...}, "outputs": {"0": "gripper close", ...}}
// Bit numbers are 0..65535; other keys ("source", comments) are ignored.
#include <map>
#include <string>

namespace wb::link {

struct IoNames {
  std::map<int, std::string> inputs, outputs;
  std::string source;  ///< the file they came from
};

/// Throws wb::Error naming the file, the key and what is wrong.
[[nodiscard]] IoNames loadIoNames(const std::string& path);
/// The same from text; `origin` names it in errors.
[[nodiscard]] IoNames parseIoNames(const std::string& jsonText, const std::string& origin);

}  // namespace wb::link
