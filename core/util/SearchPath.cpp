// SPDX-License-Identifier: Apache-2.0
#include "util/SearchPath.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#ifndef WB_RESOURCE_DIR
#define WB_RESOURCE_DIR "resources"
#endif

namespace wb::util {

namespace fs = std::filesystem;

namespace {
const char* kDataName = "tracking-workbench";

void appendList(std::vector<std::string>& out, const std::string& list, const std::string& tail) {
  std::stringstream ss(list);
  std::string d;
  while (std::getline(ss, d, ':'))
    if (!d.empty()) out.push_back(tail.empty() ? d : d + "/" + tail);
}

bool isDir(const std::string& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}
}  // namespace

std::string executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::vector<std::string> resourceSearchPath(const char* envVar, const std::string& subdir) {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv(envVar)) appendList(dirs, env, "");
  const std::string tail = std::string(kDataName) + "/" + subdir;
  const char* dataHome = std::getenv("XDG_DATA_HOME");
  const char* home = std::getenv("HOME");
  if (dataHome && *dataHome) dirs.push_back(std::string(dataHome) + "/" + tail);
  else if (home && *home) dirs.push_back(std::string(home) + "/.local/share/" + tail);
  const std::string exe = executableDir();
  const std::string beside = exe.empty() ? std::string() : exe + "/../share/" + kDataName;
  const bool installed = !beside.empty() && isDir(beside);
  // A program run from its build tree reads the source tree's data before any installed copy.
  dirs.push_back(installed ? beside + "/" + subdir : std::string(WB_RESOURCE_DIR) + "/" + subdir);
  const char* dataDirs = std::getenv("XDG_DATA_DIRS");
  appendList(dirs, dataDirs && *dataDirs ? dataDirs : "/usr/local/share:/usr/share", tail);
  return dirs;
}

std::string findResource(const char* envVar, const std::string& subdir, const std::string& name) {
  for (const auto& d : resourceSearchPath(envVar, subdir)) {
    const fs::path p = fs::path(d) / name;
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  return {};
}

}  // namespace wb::util
