// SPDX-License-Identifier: Apache-2.0
#include "engine/TimingStats.hpp"

#include <algorithm>
#include <cmath>

namespace wb::engine {

void TimingStats::reset() noexcept {
  std::fill(bins_.begin(), bins_.end(), 0);
  count_ = 0;
  min_ = max_ = 0;
  sum_ = 0;
}

double TimingStats::quantile(double p) const noexcept {
  if (count_ == 0) return 0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(std::clamp(p, 0.0, 1.0) * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[b];
    if (seen >= std::max<std::uint64_t>(rank, 1)) {
      const std::int64_t upper = (b + 1) * kBinNs;
      return static_cast<double>(std::clamp(upper, min_, max_)) * 1e-9;
    }
  }
  return static_cast<double>(max_) * 1e-9;
}

util::Percentiles TimingStats::summary() const noexcept {
  util::Percentiles s;
  s.count = count_;
  if (count_ == 0) return s;
  s.min = static_cast<double>(min_) * 1e-9;
  s.max = static_cast<double>(max_) * 1e-9;
  s.mean = sum_ / static_cast<double>(count_) * 1e-9;
  s.p50 = quantile(0.5);
  s.p99 = quantile(0.99);
  s.p999 = quantile(0.999);
  return s;
}

}  // namespace wb::engine
