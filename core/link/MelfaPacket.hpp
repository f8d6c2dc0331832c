// SPDX-License-Identifier: Apache-2.0
#pragma once
// The MELFA real-time external control packet (Mxt): 196 bytes, little-endian, IEEE-754
// floats, the same layout both ways (docs/MELFA-PROTOCOL.md). Encoded and decoded field by field; the
// 40-byte data blocks are kept raw and read through the typed accessors.
#include <array>
#include <cstddef>
#include <cstdint>

namespace wb::link {

namespace melfa {
constexpr std::size_t kPacketSize = 196;
enum Command : std::uint16_t { kNull = 0, kMove = 1, kEnd = 255 };
enum DataType : std::uint16_t {
  kNone = 0,
  kPose = 1,
  kJoint = 2,
  kPulse = 3,
  kFPose = 4,
  kFJoint = 5,
  kFPulse = 6,
  kFbPose = 7,
  kFbJoint = 8,
  kFbPulse = 9,
  kCmdCurrent = 10,
  kFbCurrent = 11,
};
enum IoType : std::uint16_t { kIoNone = 0, kIoOutput = 1, kIoInput = 2 };
/// Layouts a data type's 40 bytes follow.
enum class Layout { None, Pose, Joint, Pulse };
Layout layoutOf(std::uint16_t type) noexcept;
const char* dataTypeName(std::uint16_t type) noexcept;
}  // namespace melfa

/// One 40-byte `dat` block.
struct MelfaData {
  std::array<std::uint8_t, 40> raw{};
  // JOINT layout: float j1..j8 [rad]
  float joint(int i) const noexcept;
  void setJoint(int i, float v) noexcept;
  // POSE layout: float x, y, z [mm], a, b, c [rad], l1, l2, then uint32 sflg1, sflg2
  float poseValue(int i) const noexcept { return joint(i); }
  void setPoseValue(int i, float v) noexcept { setJoint(i, v); }
  std::uint32_t sflg(int i) const noexcept;  ///< i = 0, 1
  void setSflg(int i, std::uint32_t v) noexcept;
  // PULSE layout (also the motor-current types): int32 p1..p8
  std::int32_t pulse(int i) const noexcept;
  void setPulse(int i, std::int32_t v) noexcept;
};

/// One of the three extra monitor slots (RecvType1..3 with their data blocks).
struct MelfaMonitorSlot {
  std::uint16_t type = 0;  ///< RecvTypeN: the data type asked for (request) or carried (reply)
  std::uint16_t reserve = 0;
  MelfaData dat;
};

struct MelfaPacket {
  std::uint16_t command = melfa::kNull;
  std::uint16_t sendType = melfa::kNone;
  std::uint16_t recvType = melfa::kNone;
  std::uint16_t reserve = 0;  ///< 0 from a real controller; melfa-sim puts its target status here
  MelfaData dat;
  std::uint16_t sendIoType = melfa::kIoNone;
  std::uint16_t recvIoType = melfa::kIoNone;
  std::uint16_t bitTop = 0;
  std::uint16_t bitMask = 0;
  std::uint16_t ioData = 0;
  std::uint16_t tCount = 0;
  std::uint32_t cCount = 0;
  std::array<MelfaMonitorSlot, 3> monitor;  ///< at offsets 64, 108, 152
};

enum class DecodeStatus : std::uint8_t {
  Ok,
  WrongSize,   ///< not 196 bytes
  BadCommand,  ///< Command not NULL, MOVE or END
  BadType,     ///< a data or I/O type outside the protocol's table
  NonFinite,   ///< a JOINT/POSE block carrying NaN or inf
};
const char* decodeStatusText(DecodeStatus s) noexcept;

/// Writes exactly kPacketSize bytes.
void encode(const MelfaPacket& p, std::uint8_t* out) noexcept;
/// Reads `len` bytes; on anything but Ok, `out` is left unchanged.
DecodeStatus decode(const std::uint8_t* data, std::size_t len, MelfaPacket& out) noexcept;

}  // namespace wb::link
