// SPDX-License-Identifier: Apache-2.0
#pragma once
// Text that came from outside (a file's bytes, a packet, an argument) made safe to show in a
// message, in the GUI and inside JSON: every message that quotes input passes through here.
#include <cstddef>
#include <string>
#include <string_view>

namespace wb::util {

/// `s` with each byte that is not part of valid UTF-8, and each control character other
/// than tab, written as \xNN; longer than `maxBytes`, it is cut at a character boundary
/// and ends in "... (N bytes)". Valid UTF-8 text without controls is returned unchanged.
std::string printable(std::string_view s, std::size_t maxBytes = 2000);

/// True when `s` is valid UTF-8 without control characters other than tab.
bool isPrintable(std::string_view s) noexcept;

}  // namespace wb::util
