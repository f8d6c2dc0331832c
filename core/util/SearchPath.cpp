#include "util/SearchPath.hpp"

#include <cstdlib>
#include <sstream>

#ifndef WB_RESOURCE_DIR
#define WB_RESOURCE_DIR "resources"
#endif

namespace wb::util {

std::vector<std::string> resourceSearchPath(const char* envVar, const std::string& subdir) {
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
