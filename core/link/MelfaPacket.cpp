// SPDX-License-Identifier: Apache-2.0
#include "link/MelfaPacket.hpp"

#include <cmath>
#include <cstring>

namespace wb::link {

namespace melfa {
Layout layoutOf(std::uint16_t t) noexcept {
  switch (t) {
    case kNone: return Layout::None;
    case kPose:
    case kFPose:
    case kFbPose: return Layout::Pose;
    case kJoint:
    case kFJoint:
    case kFbJoint: return Layout::Joint;
    case kPulse:
    case kFPulse:
    case kFbPulse:
    case kCmdCurrent:
    case kFbCurrent: return Layout::Pulse;
    default: return Layout::None;
  }
}
const char* dataTypeName(std::uint16_t t) noexcept {
  static const char* names[] = {"NULL",   "POSE",    "JOINT",    "PULSE",    "FPOSE",  "FJOINT",
                                "FPULSE", "FB_POSE", "FB_JOINT", "FB_PULSE", "CMDCUR", "FBKCUR"};
  return t < 12 ? names[t] : "invalid";
}
}  // namespace melfa

namespace {
// Little-endian primitives, independent of the host's byte order.
void put16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint16_t get16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t get32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) | (static_cast<std::uint32_t>(p[2]) << 16) |
         (static_cast<std::uint32_t>(p[3]) << 24);
}
std::uint32_t floatBits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
float bitsFloat(std::uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

struct Offsets {
  static constexpr std::size_t command = 0, sendType = 2, recvType = 4, reserve = 6, dat = 8, sendIoType = 48, recvIoType = 50,
                               bitTop = 52, bitMask = 54, ioData = 56, tCount = 58, cCount = 60, monitor = 64,
                               monitorStride = 44;  // per slot: type, reserve, 40 bytes of data
};
static_assert(Offsets::monitor + 3 * Offsets::monitorStride == melfa::kPacketSize, "packet layout adds up to 196 bytes");

bool validType(std::uint16_t t) { return t <= melfa::kFbCurrent; }
bool validIo(std::uint16_t t) { return t <= melfa::kIoInput; }
bool finiteBlock(std::uint16_t type, const std::uint8_t* raw) {
  const auto layout = melfa::layoutOf(type);
  if (layout != melfa::Layout::Joint && layout != melfa::Layout::Pose) return true;
  for (int i = 0; i < 8; ++i)
    if (!std::isfinite(bitsFloat(get32(raw + 4 * i)))) return false;
  return true;
}
}  // namespace

float MelfaData::joint(int i) const noexcept { return bitsFloat(get32(raw.data() + 4 * i)); }
void MelfaData::setJoint(int i, float v) noexcept { put32(raw.data() + 4 * i, floatBits(v)); }
std::uint32_t MelfaData::sflg(int i) const noexcept { return get32(raw.data() + 32 + 4 * i); }
void MelfaData::setSflg(int i, std::uint32_t v) noexcept { put32(raw.data() + 32 + 4 * i, v); }
std::int32_t MelfaData::pulse(int i) const noexcept { return static_cast<std::int32_t>(get32(raw.data() + 4 * i)); }
void MelfaData::setPulse(int i, std::int32_t v) noexcept { put32(raw.data() + 4 * i, static_cast<std::uint32_t>(v)); }

const char* decodeStatusText(DecodeStatus s) noexcept {
  switch (s) {
    case DecodeStatus::Ok: return "ok";
    case DecodeStatus::WrongSize: return "packet is not 196 bytes";
    case DecodeStatus::BadCommand: return "unknown Command (NULL, MOVE or END expected)";
    case DecodeStatus::BadType: return "data or I/O type outside the protocol";
    case DecodeStatus::NonFinite: return "joint or pose data not finite";
  }
  return "unknown";
}

void encode(const MelfaPacket& p, std::uint8_t* o) noexcept {
  using O = Offsets;
  put16(o + O::command, p.command);
  put16(o + O::sendType, p.sendType);
  put16(o + O::recvType, p.recvType);
  put16(o + O::reserve, p.reserve);
  std::memcpy(o + O::dat, p.dat.raw.data(), 40);
  put16(o + O::sendIoType, p.sendIoType);
  put16(o + O::recvIoType, p.recvIoType);
  put16(o + O::bitTop, p.bitTop);
  put16(o + O::bitMask, p.bitMask);
  put16(o + O::ioData, p.ioData);
  put16(o + O::tCount, p.tCount);
  put32(o + O::cCount, p.cCount);
  for (std::size_t k = 0; k < 3; ++k) {
    std::uint8_t* slot = o + O::monitor + k * O::monitorStride;
    put16(slot, p.monitor[k].type);
    put16(slot + 2, p.monitor[k].reserve);
    std::memcpy(slot + 4, p.monitor[k].dat.raw.data(), 40);
  }
}

DecodeStatus decode(const std::uint8_t* d, std::size_t len, MelfaPacket& out) noexcept {
  using O = Offsets;
  if (d == nullptr || len != melfa::kPacketSize) return DecodeStatus::WrongSize;
  MelfaPacket p;
  p.command = get16(d + O::command);
  if (p.command != melfa::kNull && p.command != melfa::kMove && p.command != melfa::kEnd) return DecodeStatus::BadCommand;
  p.sendType = get16(d + O::sendType);
  p.recvType = get16(d + O::recvType);
  p.reserve = get16(d + O::reserve);
  std::memcpy(p.dat.raw.data(), d + O::dat, 40);
  p.sendIoType = get16(d + O::sendIoType);
  p.recvIoType = get16(d + O::recvIoType);
  p.bitTop = get16(d + O::bitTop);
  p.bitMask = get16(d + O::bitMask);
  p.ioData = get16(d + O::ioData);
  p.tCount = get16(d + O::tCount);
  p.cCount = get32(d + O::cCount);
  if (!validType(p.sendType) || !validType(p.recvType) || !validIo(p.sendIoType) || !validIo(p.recvIoType))
    return DecodeStatus::BadType;
  // The main block carries SendType's data; the monitor blocks carry RecvTypeN's.
  if (!finiteBlock(p.sendType, d + O::dat)) return DecodeStatus::NonFinite;
  for (std::size_t k = 0; k < 3; ++k) {
    const std::uint8_t* slot = d + O::monitor + k * O::monitorStride;
    p.monitor[k].type = get16(slot);
    p.monitor[k].reserve = get16(slot + 2);
    std::memcpy(p.monitor[k].dat.raw.data(), slot + 4, 40);
    if (!validType(p.monitor[k].type)) return DecodeStatus::BadType;
    if (!finiteBlock(p.monitor[k].type, slot + 4)) return DecodeStatus::NonFinite;
  }
  out = p;
  return DecodeStatus::Ok;
}

}  // namespace wb::link
