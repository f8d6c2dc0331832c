// SPDX-License-Identifier: Apache-2.0
#include "nmpc/Horizon.hpp"

#include <cmath>

namespace wb::nmpc {

int Horizon::steps() const { return length > 0 && step > 0 ? static_cast<int>(std::lround(length / step)) : 0; }

std::string Horizon::problem() const {
  if (!std::isfinite(length) || length < 0) return "horizon length must be >= 0 s";
  if (length == 0) return {};
  if (!std::isfinite(step) || step <= 0) return "horizon step must be > 0 s";
  if (step > length) return "horizon step must not exceed the horizon length";
  if (std::abs(steps() * step - length) > 1e-9 * length) return "horizon step must divide the horizon length";
  if (steps() > 200) return "horizon has more than 200 steps";
  return {};
}

bool Horizon::parsePreset(const std::string& name, Horizon& out) {
  if (name == "none") out = none();
  else if (name == "20ms") out = short20ms();
  else if (name == "90ms") out = long90ms();
  else if (name == "100ms") out = mpc100ms();
  else return false;
  return true;
}

}  // namespace wb::nmpc
