// SPDX-License-Identifier: Apache-2.0
#pragma once
// Console reporter that also prints, per case, the peer's time over ours ("KDL/wb").
// Benchmarks are named "<case>/wb" and "<case>/kdl".
#include <benchmark/benchmark.h>
#include <cstdio>
#include <map>
#include <string>

namespace wb::bench {

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.iterations == 0) continue;
      const std::string name = r.run_name.function_name;
      const auto slash = name.rfind('/');
      if (slash == std::string::npos) continue;
      ns_[name.substr(0, slash)][name.substr(slash + 1)] = r.GetAdjustedCPUTime();
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\n%-28s %12s %12s %10s\n", "case", "wb [ns]", "KDL [ns]", "KDL/wb");
    for (const auto& [c, t] : ns_) {
      if (!t.count("wb") || !t.count("kdl")) continue;
      std::printf("%-28s %12.1f %12.1f %9.2fx\n", c.c_str(), t.at("wb"), t.at("kdl"), t.at("kdl") / t.at("wb"));
    }
  }

 private:
  std::map<std::string, std::map<std::string, double>> ns_;
};

}  // namespace wb::bench
