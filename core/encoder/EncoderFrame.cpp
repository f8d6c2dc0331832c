// SPDX-License-Identifier: Apache-2.0
#include "encoder/EncoderFrame.hpp"

namespace wb::encoder {

std::uint8_t xorOf(const std::uint8_t* bytes, std::size_t n) noexcept {
  std::uint8_t x = 0;
  for (std::size_t i = 0; i < n; ++i) x ^= bytes[i];
  return x;
}

std::array<std::uint8_t, kPulseFrameSize> encodePulse(const PulseReply& r) noexcept {
  // IC << 2 spread over D0 (bits 0-7), D1 (8-15), D2's low nibble (16-19), D3 (20-27).
  const std::uint32_t raw = (r.count & (kCountRange - 1)) << 2;
  std::array<std::uint8_t, kPulseFrameSize> f{};
  f[0] = kCommandPulse;
  f[1] = 0x01;
  f[2] = static_cast<std::uint8_t>(raw & 0xFF);
  f[3] = static_cast<std::uint8_t>((raw >> 8) & 0xFF);
  f[4] = static_cast<std::uint8_t>((raw >> 16) & 0x0F);
  f[5] = static_cast<std::uint8_t>((raw >> 20) & 0xFF);
  f[6] = r.d4;
  f[7] = 0x00;
  f[8] = r.timer;
  f[9] = r.counter;
  f[10] = xorOf(f.data(), kPulseFrameSize - 1);
  return f;
}

std::array<std::uint8_t, kIdFrameSize> encodeId(const IdReply& r) noexcept {
  return {kCommandId, 0x01, static_cast<std::uint8_t>(r.id & 0xFF), static_cast<std::uint8_t>(r.id >> 8)};
}

const char* frameStatusText(FrameStatus s) noexcept {
  switch (s) {
    case FrameStatus::Ok: return "ok";
    case FrameStatus::BadHeader: return "not a reply header (want the command byte, then 0x01)";
    case FrameStatus::BadChecksum: return "check byte does not match the XOR of the frame";
    case FrameStatus::BadPadding: return "byte 8 is not 0x00";
  }
  return "?";
}

FrameStatus decodePulse(const std::uint8_t* b, PulseReply& out) noexcept {
  if (b[0] != kCommandPulse || b[1] != 0x01) return FrameStatus::BadHeader;
  if (xorOf(b, kPulseFrameSize) != 0) return FrameStatus::BadChecksum;
  if (b[7] != 0x00) return FrameStatus::BadPadding;
  out.count = countFromBytes(b[2], b[3], b[4], b[5]);
  out.d4 = b[6];
  out.timer = b[8];
  out.counter = b[9];
  return FrameStatus::Ok;
}

FrameStatus decodeId(const std::uint8_t* b, IdReply& out) noexcept {
  if (b[0] != kCommandId || b[1] != 0x01) return FrameStatus::BadHeader;
  out.id = static_cast<std::uint16_t>(b[2] | (b[3] << 8));
  return FrameStatus::Ok;
}

}  // namespace wb::encoder
