// SPDX-License-Identifier: Apache-2.0
#pragma once
// Replies out of a raw byte stream (a serial port's reads, or a captured stream replayed):
// finds each frame by its header, checks it, and on a bad frame slides one byte on, so it
// resynchronises after garbage, dropped or corrupted bytes. Counts good frames, bad ones
// (header or check byte) and skipped bytes; a reply that does not come within its deadline
// after a request counts as timed out (ID replies, which have no check byte, are taken only
// when an ID was asked for). Fixed buffers: nothing allocates, nothing blocks.
#include <array>
#include <cstddef>
#include <cstdint>

#include "encoder/EncoderFrame.hpp"

namespace wb::encoder {

struct ParserCounters {
  std::uint64_t good = 0, badChecksum = 0, badFrame = 0, skippedBytes = 0, timedOut = 0, ids = 0;
};

struct ParsedFrame {
  std::uint8_t command = 0;  ///< kCommandPulse or kCommandId
  PulseReply pulse;
  IdReply id;
  double time = 0;  ///< s, when its last byte arrived
};

class StreamParser {
 public:
  /// Bytes as they arrive at time `now` [s]. Decoded frames queue up for next().
  void feed(const std::uint8_t* data, std::size_t n, double now) noexcept;
  /// The oldest decoded frame; false when none is waiting.
  bool next(ParsedFrame& out) noexcept;
  /// A request `command` was sent: its reply is due by `deadline` [s]; bytes left from the
  /// previous reply are dropped. ID replies carry no check byte, so they are taken only
  /// while an ID request is pending.
  void expect(std::uint8_t command, double deadline) noexcept;
  /// Counts a timeout when the reply is overdue at `now`.
  void poll(double now) noexcept;
  const ParserCounters& counters() const { return c_; }
  std::size_t buffered() const { return len_; }

 private:
  void parse(double now) noexcept;
  void drop(std::size_t n) noexcept;
  void push(const ParsedFrame& f) noexcept;

  std::array<std::uint8_t, 64> buf_{};
  std::size_t len_ = 0;
  std::array<ParsedFrame, 32> queue_{};
  std::size_t head_ = 0, count_ = 0;
  ParserCounters c_;
  double deadline_ = -1;
  std::uint8_t expected_ = kCommandPulse;
};

/// Accumulates a 26-bit encoder count across wrap-around into an absolute count since the
/// zero: absolute = turns * 2^26 + IC - IC_zero, assuming less than half a range between
/// two readings.
class TurnCounter {
 public:
  void zero(std::uint32_t icZero) noexcept {
    zero_ = icZero;
    last_ = icZero;
    absolute_ = 0;
    started_ = true;
  }
  /// The absolute count after this reading.
  std::int64_t update(std::uint32_t ic) noexcept {
    if (!started_) zero(ic);
    std::int64_t d = static_cast<std::int64_t>(ic) - static_cast<std::int64_t>(last_);
    if (d > static_cast<std::int64_t>(kCountRange / 2)) d -= kCountRange;
    if (d < -static_cast<std::int64_t>(kCountRange / 2)) d += kCountRange;
    absolute_ += d;
    last_ = ic;
    return absolute_;
  }
  std::int64_t absolute() const { return absolute_; }

 private:
  std::uint32_t zero_ = 0, last_ = 0;
  std::int64_t absolute_ = 0;
  bool started_ = false;
};

}  // namespace wb::encoder
