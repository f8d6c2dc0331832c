// SPDX-License-Identifier: Apache-2.0
#include "encoder/StreamParser.hpp"

#include <algorithm>
#include <cstring>

namespace wb::encoder {

void StreamParser::feed(const std::uint8_t* data, std::size_t n, double now) noexcept {
  while (n > 0) {
    const std::size_t take = std::min(n, buf_.size() - len_);
    std::memcpy(buf_.data() + len_, data, take);
    len_ += take;
    data += take;
    n -= take;
    parse(now);
    if (len_ == buf_.size()) {  // nothing parses in a full buffer: garbage, let it go
      c_.skippedBytes += 1;
      drop(1);
    }
  }
}

void StreamParser::drop(std::size_t n) noexcept {
  std::memmove(buf_.data(), buf_.data() + n, len_ - n);
  len_ -= n;
}

void StreamParser::push(const ParsedFrame& f) noexcept {
  if (count_ == queue_.size()) {  // reader behind: the oldest frame goes
    head_ = (head_ + 1) % queue_.size();
    --count_;
  }
  queue_[(head_ + count_) % queue_.size()] = f;
  ++count_;
}

bool StreamParser::next(ParsedFrame& out) noexcept {
  if (count_ == 0) return false;
  out = queue_[head_];
  head_ = (head_ + 1) % queue_.size();
  --count_;
  return true;
}

void StreamParser::expect(std::uint8_t command, double deadline) noexcept {
  // Half duplex: once the master asks again, what is left of the last reply is over. A
  // frame pieced together from two replies could pass the weak XOR check (1 in 256).
  c_.skippedBytes += len_;
  len_ = 0;
  expected_ = command;
  deadline_ = deadline;
}

void StreamParser::poll(double now) noexcept {
  if (deadline_ >= 0 && now > deadline_) {
    ++c_.timedOut;
    deadline_ = -1;
  }
}

void StreamParser::parse(double now) noexcept {
  for (;;) {
    // Slide to the next possible header.
    std::size_t skip = 0;
    while (skip < len_ && buf_[skip] != kCommandPulse && !(buf_[skip] == kCommandId && expected_ == kCommandId)) ++skip;
    if (skip > 0) {
      c_.skippedBytes += skip;
      drop(skip);
    }
    if (len_ < 2) return;
    if (buf_[1] != 0x01) {  // a command byte inside garbage, not a reply's start
      ++c_.skippedBytes;
      drop(1);
      continue;
    }
    ParsedFrame f;
    f.command = buf_[0];
    f.time = now;
    if (f.command == kCommandPulse) {
      if (len_ < kPulseFrameSize) return;
      const FrameStatus s = decodePulse(buf_.data(), f.pulse);
      if (s != FrameStatus::Ok) {
        if (s == FrameStatus::BadChecksum) ++c_.badChecksum;
        else ++c_.badFrame;
        drop(1);  // resynchronise: the real start may be inside this window
        continue;
      }
      drop(kPulseFrameSize);
      ++c_.good;
    } else {
      if (len_ < kIdFrameSize) return;
      decodeId(buf_.data(), f.id);
      drop(kIdFrameSize);
      ++c_.ids;
      expected_ = kCommandPulse;
    }
    deadline_ = -1;
    push(f);
  }
}

}  // namespace wb::encoder
