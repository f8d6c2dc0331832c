#pragma once
#include <string>
#include <vector>

namespace wb::util {

/// Directories to look for data in: those in the colon-separated environment variable `envVar`
/// first, then `subdir` of the build's resources directory (compiled into wb_core, so the GUI,
/// the CLI and the tests all see the same one).
std::vector<std::string> resourceSearchPath(const char* envVar, const std::string& subdir);

}  // namespace wb::util
