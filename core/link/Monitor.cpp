// SPDX-License-Identifier: Apache-2.0
#include "link/Monitor.hpp"

#include <cctype>
#include <cmath>
#include <limits>

namespace wb::link {

void readSlot(std::uint16_t type, const MelfaData& d, std::array<double, 8>& out) noexcept {
  switch (melfa::layoutOf(type)) {
    case melfa::Layout::Joint:
    case melfa::Layout::Pose:
      for (int i = 0; i < 8; ++i) out[static_cast<std::size_t>(i)] = d.joint(i);
      break;
    case melfa::Layout::Pulse:
      for (int i = 0; i < 8; ++i) out[static_cast<std::size_t>(i)] = d.pulse(i);
      break;
    case melfa::Layout::None: out.fill(0); break;
  }
}

void writeSlot(std::uint16_t type, const std::array<double, 8>& v, MelfaData& d) noexcept {
  const auto layout = melfa::layoutOf(type);
  for (int i = 0; i < 8; ++i) {
    const double x = v[static_cast<std::size_t>(i)];
    if (layout == melfa::Layout::Pulse) {
      // Saturate rather than wrap: a clipped value on the scope is honest, a wrapped one is not.
      constexpr double lo = std::numeric_limits<std::int32_t>::min(), hi = std::numeric_limits<std::int32_t>::max();
      const double r = std::isfinite(x) ? std::round(x) : 0;
      d.setPulse(i, static_cast<std::int32_t>(r < lo ? lo : r > hi ? hi : r));
    } else if (layout != melfa::Layout::None) {
      d.setJoint(i, static_cast<float>(x));
    }
  }
}

const char* monitorUnit(std::uint16_t type) noexcept {
  if (type == melfa::kCmdCurrent || type == melfa::kFbCurrent) return "%";
  switch (melfa::layoutOf(type)) {
    case melfa::Layout::Joint: return "rad";
    case melfa::Layout::Pose: return "mm, rad";
    case melfa::Layout::Pulse: return "pulse";
    case melfa::Layout::None: break;
  }
  return "";
}

bool parseMonitorType(const std::string& s, std::uint16_t& type) noexcept {
  std::string u;
  for (char c : s) u += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  for (std::uint16_t t = 0; t <= melfa::kFbCurrent; ++t)
    if (u == melfa::dataTypeName(t)) return type = t, true;
  if (!u.empty() && u.size() <= 2 && std::isdigit(static_cast<unsigned char>(u[0])) &&
      (u.size() == 1 || std::isdigit(static_cast<unsigned char>(u[1])))) {
    const int v = std::stoi(u);
    if (v <= melfa::kFbCurrent) return type = static_cast<std::uint16_t>(v), true;
  }
  return false;
}

const char* ioWriteStateText(IoWriteState s) noexcept {
  switch (s) {
    case IoWriteState::None: return "none";
    case IoWriteState::Pending: return "waiting for the controller";
    case IoWriteState::Confirmed: return "confirmed by the controller";
    case IoWriteState::NotConfirmed: return "NOT confirmed (the outputs read back differ)";
  }
  return "?";
}

bool IoSchedule::requestWrite(const IoWrite& w) noexcept {
  if (w.id == 0 || havePending_ || haveInFlight_) return false;
  pending_ = w;
  havePending_ = true;
  state_.writeId = w.id;
  state_.write = IoWriteState::Pending;
  return true;
}

void IoSchedule::fill(MelfaPacket& p) noexcept {
  p.sendIoType = melfa::kIoNone;
  p.bitMask = 0;
  p.ioData = 0;
  if (havePending_) {  // the write, once, asking for the outputs back
    p.sendIoType = melfa::kIoOutput;
    p.recvIoType = melfa::kIoOutput;
    p.bitTop = pending_.top;
    p.bitMask = pending_.mask;
    p.ioData = pending_.data;
    inFlight_ = pending_;
    havePending_ = false;
    haveInFlight_ = true;
    waited_ = 0;
    return;
  }
  if (haveInFlight_) {                 // read the written window back until it shows the new bits
    if (++waited_ > kConfirmCycles) {  // counted per exchange: lost replies end the wait too
      state_.write = IoWriteState::NotConfirmed;
      haveInFlight_ = false;
    } else {
      p.recvIoType = melfa::kIoOutput;
      p.bitTop = inFlight_.top;
      return;
    }
  }
  readOutputs_ = !readOutputs_;
  p.recvIoType = readOutputs_ ? melfa::kIoOutput : melfa::kIoInput;
  p.bitTop = state_.window;
}

void IoSchedule::take(const MelfaPacket& r) noexcept {
  // The reply's SendIOType says what its IoData holds, BitTop where it starts.
  if (r.sendIoType == melfa::kIoOutput && haveInFlight_ && r.bitTop == inFlight_.top &&
      ((r.ioData ^ inFlight_.data) & inFlight_.mask) == 0) {
    state_.write = IoWriteState::Confirmed;
    haveInFlight_ = false;
  }
  if (r.bitTop != state_.window) return;
  if (r.sendIoType == melfa::kIoInput) {
    state_.inputs = r.ioData;
    state_.inputsValid = true;
  } else if (r.sendIoType == melfa::kIoOutput) {
    state_.outputs = r.ioData;
    state_.outputsValid = true;
  }
}

}  // namespace wb::link
