// SPDX-License-Identifier: Apache-2.0
#include "util/Printable.hpp"

#include <cstdint>

namespace wb::util {
namespace {

// Length of the valid UTF-8 sequence starting at s[i] (1..4), or 0 when it is not one.
// Overlong forms, surrogates and code points above U+10FFFF are invalid (RFC 3629).
std::size_t sequenceLength(std::string_view s, std::size_t i) noexcept {
  const auto b = [&](std::size_t k) { return static_cast<std::uint8_t>(s[k]); };
  const std::uint8_t c = b(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  std::uint8_t lo = 0x80, hi = 0xBF;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
  return n;
}

bool isControl(std::uint8_t c) noexcept { return (c < 0x20 && c != '\t') || c == 0x7F; }

}  // namespace

bool isPrintable(std::string_view s) noexcept {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = sequenceLength(s, i);
    if (n == 0 || (n == 1 && isControl(static_cast<std::uint8_t>(s[i])))) return false;
    i += n;
  }
  return true;
}

std::string printable(std::string_view s, std::size_t maxBytes) {
  if (s.size() <= maxBytes && isPrintable(s)) return std::string(s);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(s.size() < maxBytes ? s.size() + 16 : maxBytes + 32);
  std::size_t i = 0;
  while (i < s.size() && out.size() < maxBytes) {
    const std::size_t n = sequenceLength(s, i);
    const auto c = static_cast<std::uint8_t>(s[i]);
    if (n == 0 || (n == 1 && isControl(c))) {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xF];
      ++i;
    } else {
      out.append(s.substr(i, n));
      i += n;
    }
  }
  if (i < s.size()) out += "... (" + std::to_string(s.size()) + " bytes)";
  return out;
}

}  // namespace wb::util
