#pragma once
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#ifndef WB_RESOURCE_DIR
#define WB_RESOURCE_DIR "resources"
#endif

namespace wb::util {

/// Directories to look for data in: those in the colon-separated environment variable `envVar`
/// first, then `subdir` of the build's resources directory.
inline std::vector<std::string> resourceSearchPath(const char* envVar, const std::string& subdir) {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv(envVar)) {
    std::stringstream ss(env);
    std::string d;
    while (std::getline(ss, d, ':'))
      if (!d.empty()) dirs.push_back(d);
  }
  dirs.push_back(std::string(WB_RESOURCE_DIR) + "/" + subdir);
  return dirs;
}

}  // namespace wb::util
