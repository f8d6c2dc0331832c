// SPDX-License-Identifier: Apache-2.0
#include "link/IoBank.hpp"

#include <cmath>

namespace wb::link {

std::uint16_t IoBank::read(bool outputs, int top) const noexcept {
  const auto& b = outputs ? out_ : in_;
  std::uint16_t v = 0;
  for (int k = 0; k < 16; ++k)
    if (bit(b, top + k)) v = static_cast<std::uint16_t>(v | (1u << k));
  return v;
}

bool IoBank::write(int top, std::uint16_t mask, std::uint16_t data) noexcept {
  if (top < 0 || top + 16 > kBits) return false;
  for (int k = 0; k < 16; ++k)
    if (mask & (1u << k)) out_[static_cast<std::size_t>(top + k)] = (data >> k) & 1u;
  ++writes_;
  return true;
}

void IoBank::simulateInputs(double t) noexcept {
  in_[0] = 1;
  in_[1] = 1;
  in_[2] = static_cast<std::uint8_t>(static_cast<long>(std::floor(t / 2.0)) & 1);
  in_[3] = 1;
  for (int k = 0; k < 16; ++k) in_[static_cast<std::size_t>(16 + k)] = out_[static_cast<std::size_t>(k)];
}

void IoBank::answer(const MelfaPacket& req, MelfaPacket& rep, double time) noexcept {
  rep.sendIoType = melfa::kIoNone;
  rep.recvIoType = melfa::kIoNone;
  rep.bitTop = req.bitTop;
  rep.bitMask = 0;
  rep.ioData = 0;
  const int top = req.bitTop;
  const bool inBank = top + 16 <= kBits;
  if (req.sendIoType == melfa::kIoOutput && inBank) write(top, req.bitMask, req.ioData);
  simulateInputs(time);
  if (!inBank || req.recvIoType == melfa::kIoNone) return;
  rep.sendIoType = req.recvIoType;
  rep.ioData = read(req.recvIoType == melfa::kIoOutput, top);
}

}  // namespace wb::link
