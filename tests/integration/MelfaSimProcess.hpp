// SPDX-License-Identifier: Apache-2.0
#pragma once
// Starts melfa-sim on a free loopback port for a test and stops it (SIGTERM) at the end,
// collecting its JSON counters.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

extern char** environ;

namespace wb::test {

class MelfaSimProcess {
 public:
  explicit MelfaSimProcess(const std::vector<std::string>& extra) {
    std::vector<std::string> args{WB_MELFA_SIM, "--port", "0", "--json"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int fds[2];
    if (pipe(fds) != 0) return;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    if (posix_spawn(&pid_, WB_MELFA_SIM, &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
    close(fds[1]);
    out_ = fdopen(fds[0], "r");
    char line[256] = {};
    if (pid_ > 0 && out_ && std::fgets(line, sizeof line, out_)) {
      const std::string l = line;  // "melfa-sim: listening on 127.0.0.1:PORT (...)"
      const auto addr = l.find("127.0.0.1:");
      if (addr != std::string::npos) port_ = std::atoi(l.c_str() + addr + 10);
    }
  }
  ~MelfaSimProcess() { stop(); }
  int port() const { return port_; }

  /// SIGTERM, wait, and the counters it printed.
  nlohmann::json stop() {
    if (pid_ <= 0) return counters_;
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    std::string rest;
    char buf[512];
    while (out_ && std::fgets(buf, sizeof buf, out_)) rest += buf;
    if (out_) std::fclose(out_);
    out_ = nullptr;
    try {
      counters_ = nlohmann::json::parse(rest);
    } catch (...) {
      ADD_FAILURE() << "melfa-sim printed no counters: " << rest;
    }
    return counters_;
  }

 private:
  pid_t pid_ = -1;
  FILE* out_ = nullptr;
  int port_ = 0;
  nlohmann::json counters_;
};

}  // namespace wb::test
