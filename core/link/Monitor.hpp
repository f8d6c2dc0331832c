// SPDX-License-Identifier: Apache-2.0
#pragma once
// The servo and I/O monitor of the MELFA link: the three extra data slots of every reply
// (RecvType1..3: command and feedback currents, feedback pulses, filtered command...) read
// in their physical units, and the packet's I/O fields (BitTop, BitMask, IoData). Plain,
// fixed-size data: it travels inside LinkFeedback and the engine's cycle samples.
#include <array>
#include <cstdint>
#include <string>

#include "link/MelfaPacket.hpp"

namespace wb::link {

constexpr int kMonitorSlots = 3;
using MonitorTypes = std::array<std::uint16_t, kMonitorSlots>;
/// What the workbench asks for unless told otherwise: both motor currents and the encoders.
constexpr MonitorTypes kDefaultMonitorTypes{melfa::kCmdCurrent, melfa::kFbCurrent, melfa::kFbPulse};

struct MonitorSlot {
  std::uint16_t type = melfa::kNone;  ///< what the controller put in this slot (kNone: nothing)
  std::array<double, 8> v{};          ///< in the type's unit (monitorUnit)
};
using MonitorValues = std::array<MonitorSlot, kMonitorSlots>;

/// A slot's 40 bytes as numbers: JOINT layout in rad, POSE as x, y, z [mm], a, b, c [rad],
/// l1, l2, PULSE layout as integers (pulses, or motor current in %).
void readSlot(std::uint16_t type, const MelfaData& d, std::array<double, 8>& out) noexcept;
void writeSlot(std::uint16_t type, const std::array<double, 8>& v, MelfaData& d) noexcept;
/// "rad", "mm, rad", "pulse" or "%" (empty for NULL).
const char* monitorUnit(std::uint16_t type) noexcept;
/// A type by its protocol name (CMDCUR, FB_PULSE, ...; case-insensitive) or number.
[[nodiscard]] bool parseMonitorType(const std::string& s, std::uint16_t& type) noexcept;

/// A one-off change of output bits, sent only on an explicit user action.
struct IoWrite {
  std::uint16_t top = 0;   ///< first output bit of the 16-bit window
  std::uint16_t mask = 0;  ///< the bits to change
  std::uint16_t data = 0;  ///< their new values
  std::uint32_t id = 0;    ///< the caller's number for this write (non-zero), echoed when confirmed
};

enum class IoWriteState : std::uint8_t { None, Pending, Confirmed, NotConfirmed };
const char* ioWriteStateText(IoWriteState s) noexcept;

/// The I/O the controller last reported.
struct IoState {
  std::uint16_t window = 0;  ///< first bit of the 16 bits read each cycle
  std::uint16_t inputs = 0, outputs = 0;
  bool inputsValid = false, outputsValid = false;
  std::uint32_t writeId = 0;  ///< the last write asked for
  IoWriteState write = IoWriteState::None;
};

/// The PC's side of the I/O fields. Each cycle reads 16 bits at the window, inputs and
/// outputs alternately. A write goes out once (SendIOType OUTPUT with BitTop, BitMask,
/// IoData) and is confirmed by reading the outputs back until they show the new bits, or
/// reported not confirmed after `confirmCycles`; it is never sent twice.
class IoSchedule {
 public:
  static constexpr int kConfirmCycles = 20;
  void setWindow(std::uint16_t top) noexcept {
    if (top != state_.window) state_.inputsValid = state_.outputsValid = false;
    state_.window = top;
  }
  /// False when a write is still waiting for its confirmation (or the id is 0).
  bool requestWrite(const IoWrite& w) noexcept;
  /// Put this cycle's I/O fields into an outgoing packet.
  void fill(MelfaPacket& p) noexcept;
  /// Read the I/O fields of the reply.
  void take(const MelfaPacket& reply) noexcept;
  const IoState& state() const noexcept { return state_; }

 private:
  IoState state_;
  IoWrite pending_, inFlight_;
  bool havePending_ = false, haveInFlight_ = false;
  int waited_ = 0;
  bool readOutputs_ = false;
};

}  // namespace wb::link
