// SPDX-License-Identifier: Apache-2.0
#pragma once
// What melfa-sim does to its replies on request: the network and controller faults the
// engine must survive or stop safely on. Seeded, so a fault run can be repeated.
#include <cstdint>
#include <random>
#include <vector>

namespace wb::melfasim {

struct FaultConfig {
  double loss = 0;      ///< probability a reply is dropped
  double delayMs = 0;   ///< every reply sent this much later
  double jitterMs = 0;  ///< plus a uniform random 0..jitter
  int burstLoss = 0;    ///< drop this many consecutive replies, once, from exchange burstAt
  long burstAt = 200;
  double corrupt = 0;    ///< probability a reply is corrupted (size, Command, type, NaN or a joint jump)
  double duplicate = 0;  ///< probability a reply is sent twice
  double reorder = 0;    ///< probability a reply is held back and sent after the next one
  long stopAfter = 0;    ///< stop answering after this many exchanges (0: never)
  std::uint32_t seed = 1;
};

struct FaultCounters {
  std::uint64_t dropped = 0, burstDropped = 0, corrupted = 0, duplicated = 0, reordered = 0, delayed = 0;
};

/// Decides per reply; the server applies the verdict.
class FaultInjector {
 public:
  explicit FaultInjector(const FaultConfig& c) : cfg_(c), rng_(c.seed) {}
  const FaultConfig& config() const { return cfg_; }
  const FaultCounters& counters() const { return counters_; }

  /// True when the reply to exchange number `exchange` (1-based) must not be sent.
  bool drop(long exchange);
  /// Corrupt the 196-byte reply in place (may change its size); true if it did.
  bool corrupt(std::vector<std::uint8_t>& bytes);
  bool duplicate();
  bool reorder();
  /// Delay of this reply in seconds.
  double delay();
  bool stopped(long exchange) const { return cfg_.stopAfter > 0 && exchange > cfg_.stopAfter; }

 private:
  bool chance(double p) { return p > 0 && std::uniform_real_distribution<double>(0, 1)(rng_) < p; }
  FaultConfig cfg_;
  std::mt19937 rng_;
  FaultCounters counters_;
};

}  // namespace wb::melfasim
