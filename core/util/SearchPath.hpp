// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <string>
#include <vector>

namespace wb::util {

/// The directory of the running executable (from /proc/self/exe; empty when unknown).
std::string executableDir();

/// Directories to look for data in, first match wins:
/// 1. the colon-separated environment variable `envVar` (an explicit choice),
/// 2. the user's own: $XDG_DATA_HOME (default ~/.local/share)/tracking-workbench/`subdir`,
/// 3. next to the program: <executable>/../share/tracking-workbench/`subdir` (an installed
///    tree); for a program with none beside it (run from its build tree), the source tree's
///    resources/`subdir` instead, so that the build tree works as it is,
/// 4. $XDG_DATA_DIRS (default /usr/local/share:/usr/share)/tracking-workbench/`subdir`.
std::vector<std::string> resourceSearchPath(const char* envVar, const std::string& subdir);

/// The first existing file `name` in resourceSearchPath(envVar, subdir) (empty when none).
std::string findResource(const char* envVar, const std::string& subdir, const std::string& name);

}  // namespace wb::util
