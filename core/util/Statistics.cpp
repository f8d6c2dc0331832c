// SPDX-License-Identifier: Apache-2.0
#include "util/Statistics.hpp"

#include <algorithm>
#include <cmath>

namespace wb::util {

double nearestRank(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0;
  const double n = static_cast<double>(sorted.size());
  const double rank = std::ceil(std::clamp(p, 0.0, 1.0) * n);  // 1-based
  const auto index = static_cast<std::size_t>(std::max(1.0, rank)) - 1;
  return sorted[std::min(index, sorted.size() - 1)];
}

Percentiles percentiles(std::vector<double> samples) {
  Percentiles s;
  s.count = samples.size();
  if (samples.empty()) return s;
  std::sort(samples.begin(), samples.end());
  s.min = samples.front();
  s.max = samples.back();
  double sum = 0;
  for (double x : samples) sum += x;
  s.mean = sum / static_cast<double>(samples.size());
  s.p50 = nearestRank(samples, 0.5);
  s.p99 = nearestRank(samples, 0.99);
  s.p999 = nearestRank(samples, 0.999);
  return s;
}

}  // namespace wb::util
