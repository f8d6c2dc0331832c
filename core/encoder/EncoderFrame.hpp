// SPDX-License-Identifier: Apache-2.0
#pragma once
// The RV-2F's servo-encoder frames on its RS-485 bus (thesis appendix B):
// the master sends one command byte, the encoder answers starting with the same byte.
//   0x92 "send ID":        92 01 D0 D1                                   (4 bytes)
//   0x1A "send pulse sum": 1A 01 D0 D1 D2 D3 D4 00 Timer Counter+4 CS     (11 bytes)
// CS is the XOR of the ten bytes before it (an intact frame's bytes XOR to zero). The
// position is IC = (D3 << 20 | (D2 & 0x0F) << 16 | D1 << 8 | D0) >> 2, a 26-bit count.
#include <array>
#include <cstddef>
#include <cstdint>

namespace wb::encoder {

constexpr std::uint8_t kCommandId = 0x92, kCommandPulse = 0x1A;
constexpr std::size_t kIdFrameSize = 4, kPulseFrameSize = 11;
constexpr std::uint32_t kCountBits = 26, kCountRange = 1u << kCountBits;

struct IdReply {
  std::uint16_t id = 0;  ///< D0 | D1 << 8
};

struct PulseReply {
  std::uint32_t count = 0;  ///< IC, 0 .. 2^26 - 1
  std::uint8_t d4 = 0;      ///< carried as received (status bits in the maker's notes)
  std::uint8_t timer = 0;
  std::uint8_t counter = 0;  ///< the encoder's frame counter (+4 per frame)
};

/// IC from the data bytes.
constexpr std::uint32_t countFromBytes(std::uint8_t d0, std::uint8_t d1, std::uint8_t d2, std::uint8_t d3) {
  return ((static_cast<std::uint32_t>(d3) << 20) | (static_cast<std::uint32_t>(d2 & 0x0F) << 16) |
          (static_cast<std::uint32_t>(d1) << 8) | d0) >>
         2;
}

std::uint8_t xorOf(const std::uint8_t* bytes, std::size_t n) noexcept;

/// A pulse-sum reply carrying `count` (what an encoder would send; for tests and replays).
std::array<std::uint8_t, kPulseFrameSize> encodePulse(const PulseReply& r) noexcept;
std::array<std::uint8_t, kIdFrameSize> encodeId(const IdReply& r) noexcept;

enum class FrameStatus { Ok, BadHeader, BadChecksum, BadPadding };
const char* frameStatusText(FrameStatus s) noexcept;

/// Decode exactly kPulseFrameSize bytes.
FrameStatus decodePulse(const std::uint8_t* bytes, PulseReply& out) noexcept;
/// Decode exactly kIdFrameSize bytes.
FrameStatus decodeId(const std::uint8_t* bytes, IdReply& out) noexcept;

}  // namespace wb::encoder
