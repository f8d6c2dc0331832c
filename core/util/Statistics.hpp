// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one summary of a set of durations or errors the workbench reports everywhere (engine
// timing, NMPC step times, vision pipeline times): count, min, mean, median, p99, p99.9 and
// max. Percentiles of samples are nearest-rank: the smallest sample with at least that share
// of the samples at or below it.
#include <cstdint>
#include <vector>

namespace wb::util {

struct Percentiles {
  double min = 0, mean = 0, p50 = 0, p99 = 0, p999 = 0, max = 0;
  std::uint64_t count = 0;
};

/// The nearest-rank p-quantile (0 <= p <= 1) of samples sorted ascending; 0 when empty.
[[nodiscard]] double nearestRank(const std::vector<double>& sorted, double p);
/// The summary of `samples` (taken by value: they are sorted).
[[nodiscard]] Percentiles percentiles(std::vector<double> samples);

}  // namespace wb::util
