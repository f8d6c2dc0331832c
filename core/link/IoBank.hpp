// SPDX-License-Identifier: Apache-2.0
#pragma once
// The emulated controller's I/O: 256 input and 256 output bits answered through the real-
// time packet's I/O fields. Some inputs are simulated so that a monitor has something to
// show (resources/io/melfa-sim.json names them):
//   input 0 servo on, 1 external operation enabled, 2 a part-present sensor that toggles
//   every 2 s, 3 door closed; inputs 16..31 are outputs 0..15 wired back (a loop-back
//   harness, so that a write can be seen on the inputs too).
#include <array>
#include <cstdint>

#include "link/MelfaPacket.hpp"

namespace wb::link {

class IoBank {
 public:
  static constexpr int kBits = 256;
  /// Answer the request's I/O fields in the reply: apply an output write, then report the
  /// 16 bits at BitTop of what RecvIOType asks for. A window beyond the bank is answered
  /// with SendIOType NULL (nothing reported, nothing written).
  void answer(const MelfaPacket& req, MelfaPacket& rep, double time) noexcept;
  std::uint16_t read(bool outputs, int top) const noexcept;
  bool write(int top, std::uint16_t mask, std::uint16_t data) noexcept;
  std::uint64_t writes() const noexcept { return writes_; }

 private:
  void simulateInputs(double time) noexcept;
  bool bit(const std::array<std::uint8_t, kBits>& b, int i) const noexcept { return b[static_cast<std::size_t>(i)] != 0; }
  std::array<std::uint8_t, kBits> in_{}, out_{};
  std::uint64_t writes_ = 0;
};

}  // namespace wb::link
