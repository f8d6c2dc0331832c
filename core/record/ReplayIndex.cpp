// SPDX-License-Identifier: Apache-2.0
#include "record/ReplayIndex.hpp"

#include <cmath>
#include <string>

namespace wb::record {

std::size_t rowAt(const std::vector<double>& t, double time) {
  const auto it = std::upper_bound(t.begin(), t.end(), time);
  return it == t.begin() ? 0 : static_cast<std::size_t>(it - t.begin()) - 1;
}

std::vector<StopEvent> stopEvents(const Recording& r) {
  std::vector<StopEvent> out;
  const auto* t = r.column("t_s");
  const auto* code = r.column("stop_code");
  if (!t || !code) return out;
  int previous = 0;
  for (std::size_t i = 0; i < code->size(); ++i) {
    const double c = (*code)[i];
    const int now = std::isfinite(c) ? static_cast<int>(c) : 0;
    if (now != 0 && now != previous) {
      const auto named = r.info.stopCodes.find(now);
      out.push_back({(*t)[i], now, named != r.info.stopCodes.end() ? named->second : "stop " + std::to_string(now)});
    }
    previous = now;
  }
  return out;
}

}  // namespace wb::record
