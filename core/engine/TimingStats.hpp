// SPDX-License-Identifier: Apache-2.0
#pragma once
// Running statistics of a duration (wake latency, compute time, period): min, mean, max
// exactly, percentiles from a fixed 1 us histogram. add() never allocates.
#include <cstdint>
#include <vector>

#include "util/Statistics.hpp"

namespace wb::engine {

class TimingStats {
 public:
  static constexpr std::int64_t kBinNs = 1000;  ///< 1 us bins
  static constexpr int kBins = 50000;           ///< up to 50 ms; longer ones land in the last bin (max stays exact)

  TimingStats() : bins_(kBins, 0) {}
  void add(std::int64_t ns) noexcept {
    if (ns < 0) ns = 0;
    if (count_ == 0 || ns < min_) min_ = ns;
    if (ns > max_) max_ = ns;
    sum_ += static_cast<double>(ns);
    ++count_;
    const std::int64_t b = ns / kBinNs;
    ++bins_[b >= kBins ? kBins - 1 : static_cast<int>(b)];
  }
  void reset() noexcept;
  std::uint64_t count() const { return count_; }
  /// The p-quantile (0..1) in seconds: the upper edge of the bin it falls in, capped at max.
  double quantile(double p) const noexcept;
  util::Percentiles summary() const noexcept;  ///< s
  const std::vector<std::uint64_t>& bins() const { return bins_; }

 private:
  std::vector<std::uint64_t> bins_;
  std::uint64_t count_ = 0;
  std::int64_t min_ = 0, max_ = 0;
  double sum_ = 0;
};

}  // namespace wb::engine
