// SPDX-License-Identifier: Apache-2.0
#pragma once
// Numbers appended to text the way the recorder and its readers need them: the shortest
// text that reads back as the same double (std::to_chars), no locale, no allocation beyond
// the string's own growth.
#include <charconv>
#include <string>

namespace wb::util {

inline void appendNumber(std::string& b, double v) {
  char tmp[32];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  b.append(tmp, r.ptr);
}

inline void appendInt(std::string& b, long long v) {
  char tmp[24];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  b.append(tmp, r.ptr);
}

}  // namespace wb::util
