// SPDX-License-Identifier: Apache-2.0
#include "FaultInjector.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace wb::melfasim {

bool FaultInjector::drop(long exchange) {
  if (cfg_.burstLoss > 0 && exchange >= cfg_.burstAt && exchange < cfg_.burstAt + cfg_.burstLoss) {
    ++counters_.burstDropped;
    return true;
  }
  if (chance(cfg_.loss)) {
    ++counters_.dropped;
    return true;
  }
  return false;
}

bool FaultInjector::corrupt(std::vector<std::uint8_t>& b) {
  if (!chance(cfg_.corrupt)) return false;
  ++counters_.corrupted;
  switch (rng_() % 5) {
    case 0:  // truncated or padded datagram
      b.resize((rng_() % 2) ? rng_() % 196 : 196 + 1 + rng_() % 64, 0xA5);
      break;
    case 1:  // Command outside NULL / MOVE / END
      b[0] = 7;
      b[1] = 0;
      break;
    case 2:  // SendType outside the protocol's table
      b[2] = 99;
      b[3] = 0;
      break;
    case 3: {  // a NaN in the joint data
      const float nan = std::numeric_limits<float>::quiet_NaN();
      std::memcpy(b.data() + 8 + 4 * (rng_() % 6), &nan, 4);
      break;
    }
    default: {  // a joint value jumps by a radian or more: decodes, but no arm moves like that
      const std::size_t off = 8 + 4 * (rng_() % 6);
      float v;
      std::memcpy(&v, b.data() + off, 4);
      v += (rng_() % 2 ? 1.0f : -1.0f) * (1.0f + static_cast<float>(rng_() % 3));
      std::memcpy(b.data() + off, &v, 4);
      break;
    }
  }
  return true;
}

bool FaultInjector::duplicate() {
  if (!chance(cfg_.duplicate)) return false;
  ++counters_.duplicated;
  return true;
}

bool FaultInjector::reorder() {
  if (!chance(cfg_.reorder)) return false;
  ++counters_.reordered;
  return true;
}

double FaultInjector::delay() {
  double d = cfg_.delayMs;
  if (cfg_.jitterMs > 0) d += std::uniform_real_distribution<double>(0, cfg_.jitterMs)(rng_);
  if (d > 0) ++counters_.delayed;
  return d * 1e-3;
}

}  // namespace wb::melfasim
