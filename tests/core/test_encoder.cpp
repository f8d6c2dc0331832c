// SPDX-License-Identifier: Apache-2.0
// The RV-2F encoder bus decoder: frames against the appendix's layout and IC formula, every
// single-byte corruption of a valid frame detected, resynchronisation after random garbage
// and dropped bytes, turn counting across the 26-bit wrap-around, timeouts.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "encoder/EncoderFrame.hpp"
#include "encoder/StreamParser.hpp"

using namespace wb::encoder;

TEST(EncoderFrame, LayoutAndCountFollowTheAppendix) {
  // IC = (D3 << 20 | (D2 & 0xF) << 16 | D1 << 8 | D0) >> 2, by hand for one frame.
  const std::uint8_t frame[11] = {0x1A, 0x01, 0x34, 0x12, 0xF5, 0xAB, 0x00, 0x00, 0x07, 0x10, 0x00};
  std::uint8_t f[11];
  std::copy(frame, frame + 11, f);
  f[10] = xorOf(f, 10);
  PulseReply r;
  ASSERT_EQ(decodePulse(f, r), FrameStatus::Ok);
  EXPECT_EQ(r.count, ((0xABu << 20) | (0x5u << 16) | (0x12u << 8) | 0x34u) >> 2) << "D2's high nibble is not part of the count";
  EXPECT_EQ(r.timer, 0x07);
  EXPECT_EQ(r.counter, 0x10);
  EXPECT_EQ(xorOf(f, 11), 0);
  std::mt19937 rng(1);
  std::uniform_int_distribution<std::uint32_t> c(0, kCountRange - 1);
  for (int k = 0; k < 1000; ++k) {
    PulseReply in;
    in.count = c(rng);
    in.counter = static_cast<std::uint8_t>(4 * k);
    PulseReply out;
    const auto e = encodePulse(in);
    ASSERT_EQ(decodePulse(e.data(), out), FrameStatus::Ok);
    EXPECT_EQ(out.count, in.count);
    EXPECT_EQ(out.counter, in.counter);
  }
  IdReply id;
  const std::uint8_t idFrame[4] = {0x92, 0x01, 0x21, 0x43};
  ASSERT_EQ(decodeId(idFrame, id), FrameStatus::Ok);
  EXPECT_EQ(id.id, 0x4321);
}

TEST(EncoderFrame, EverySingleByteCorruptionIsDetected) {
  std::mt19937 rng(2);
  std::uniform_int_distribution<std::uint32_t> c(0, kCountRange - 1);
  int checked = 0;
  for (int k = 0; k < 50; ++k) {
    PulseReply in;
    in.count = c(rng);
    in.timer = static_cast<std::uint8_t>(k);
    const auto good = encodePulse(in);
    for (std::size_t pos = 0; pos < kPulseFrameSize; ++pos)
      for (int v = 0; v < 256; ++v) {
        if (v == good[pos]) continue;
        auto bad = good;
        bad[pos] = static_cast<std::uint8_t>(v);
        PulseReply out;
        EXPECT_NE(decodePulse(bad.data(), out), FrameStatus::Ok) << "byte " << pos << " = " << v;
        // Through the stream parser too: nothing decodes from the corrupted frame.
        StreamParser p;
        p.feed(bad.data(), bad.size(), 0.0);
        ParsedFrame f;
        EXPECT_FALSE(p.next(f)) << "byte " << pos << " = " << v;
        EXPECT_EQ(p.counters().good, 0u);
        ++checked;
      }
  }
  EXPECT_EQ(checked, 50 * 11 * 255);
}

TEST(StreamParser, ResynchronisesAfterGarbageAndDroppedBytes) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> byte(0, 255), garbageLen(0, 15), chunk(1, 9), coin(0, 9);
  std::vector<std::uint8_t> stream;
  std::vector<std::uint32_t> sent;
  int damaged = 0;
  for (int k = 0; k < 2000; ++k) {
    for (int g = garbageLen(rng); g > 0; --g) stream.push_back(static_cast<std::uint8_t>(byte(rng)));
    PulseReply r;
    r.count = static_cast<std::uint32_t>(k * 977) % kCountRange;
    r.counter = static_cast<std::uint8_t>(4 * k);
    auto f = encodePulse(r);
    if (coin(rng) == 0) {  // one in ten frames loses a byte on the wire
      const int at = byte(rng) % static_cast<int>(kPulseFrameSize);
      stream.insert(stream.end(), f.begin(), f.begin() + at);
      stream.insert(stream.end(), f.begin() + at + 1, f.end());
      ++damaged;
      continue;
    }
    stream.insert(stream.end(), f.begin(), f.end());
    sent.push_back(r.count);
  }
  StreamParser p;
  std::vector<std::uint32_t> got;
  for (std::size_t i = 0; i < stream.size();) {  // read in random chunks, as a port delivers
    const auto n = std::min<std::size_t>(static_cast<std::size_t>(chunk(rng)), stream.size() - i);
    p.feed(stream.data() + i, n, 0.0);
    i += n;
    ParsedFrame f;
    while (p.next(f)) got.push_back(f.pulse.count);
  }
  // Every intact frame comes out, in order; random garbage may forge a valid frame only by
  // matching header, padding and check byte (about 1 in 2^24 per position).
  std::size_t j = 0;
  for (std::uint32_t want : sent) {
    while (j < got.size() && got[j] != want) ++j;
    ASSERT_LT(j, got.size()) << "frame with count " << want << " lost";
    ++j;
  }
  EXPECT_LE(got.size(), sent.size() + 2);
  EXPECT_EQ(p.counters().good, got.size());
  EXPECT_GT(p.counters().skippedBytes, 0u);
  EXPECT_GT(p.counters().badChecksum + p.counters().badFrame, static_cast<std::uint64_t>(damaged / 2));
}

TEST(StreamParser, IdRepliesOnlyWhenAskedAndTimeouts) {
  StreamParser p;
  const auto id = encodeId({0x0102});
  p.feed(id.data(), id.size(), 0.0);
  ParsedFrame f;
  EXPECT_FALSE(p.next(f)) << "an unasked-for ID (no check byte) is not taken";
  p.expect(kCommandId, 1.0);
  p.feed(id.data(), id.size(), 0.5);
  ASSERT_TRUE(p.next(f));
  EXPECT_EQ(f.command, kCommandId);
  EXPECT_EQ(f.id.id, 0x0102);
  p.poll(2.0);
  EXPECT_EQ(p.counters().timedOut, 0u) << "answered in time";
  p.expect(kCommandPulse, 3.0);
  p.poll(2.5);
  EXPECT_EQ(p.counters().timedOut, 0u);
  p.poll(3.5);
  EXPECT_EQ(p.counters().timedOut, 1u);
}

TEST(TurnCounter, CountsTurnsAcrossTheWrapAround) {
  TurnCounter t;
  t.zero(kCountRange - 100);
  EXPECT_EQ(t.update(kCountRange - 50), 50);
  EXPECT_EQ(t.update(30), 130) << "forward across the wrap";
  std::int64_t expect = 130;
  std::uint32_t ic = 30;
  for (int k = 0; k < 3 * 64; ++k) {  // three turns forward in steps below half a range
    ic = (ic + kCountRange / 64) % kCountRange;
    expect += kCountRange / 64;
    EXPECT_EQ(t.update(ic), expect);
  }
  for (int k = 0; k < 5 * 64; ++k) {  // five back
    ic = (ic + kCountRange - kCountRange / 64) % kCountRange;
    expect -= kCountRange / 64;
    EXPECT_EQ(t.update(ic), expect);
  }
  EXPECT_EQ(t.absolute(), 130 - 2 * static_cast<std::int64_t>(kCountRange));
}

#include <sstream>

#include "encoder/Capture.hpp"

TEST(Capture, GeneratedTrafficReplaysToTheTrueCountsWithEveryFaultCounted) {
  GeneratorOptions o;
  o.duration = 0.5;
  o.garbageRate = 0.05;
  o.dropRate = 0.03;
  o.corruptRate = 0.03;
  o.silenceRate = 0.02;
  const GeneratedCapture g = generateCapture(o);
  // Through the text format and back, as a file would go.
  std::stringstream file;
  writeCapture(file, g.transfers);
  const auto back = readCapture(file, "capture.txt");
  ASSERT_EQ(back.size(), g.transfers.size());
  const auto axes = replay(back, o.axes);
  ASSERT_EQ(axes.size(), 6u);
  for (int a = 0; a < o.axes; ++a) {
    const auto& r = axes[static_cast<std::size_t>(a)];
    const auto& truth = g.truth[static_cast<std::size_t>(a)];
    EXPECT_EQ(r.count, truth) << "axis " << a + 1 << ": every intact frame, nothing else";
    EXPECT_EQ(r.counters.good, truth.size());
    const std::uint64_t requests = static_cast<std::uint64_t>(std::floor(o.duration * o.requestRate));
    EXPECT_EQ(r.counters.good + r.counters.timedOut, requests) << "each request answered or timed out";
    EXPECT_GT(r.counters.timedOut, 0u);
    EXPECT_GT(r.counters.skippedBytes, 0u);
    // The motion is a sine of peak 0.7 turns/s: turns counted across the wrap, never a jump.
    for (std::size_t k = 1; k < r.absolute.size(); ++k)
      EXPECT_LT(std::llabs(r.absolute[k] - r.absolute[k - 1]), static_cast<long long>(kCountRange / 100)) << "axis " << a + 1;
  }
  // Deterministic for a seed.
  std::stringstream again;
  writeCapture(again, generateCapture(o).transfers);
  std::stringstream first;
  writeCapture(first, g.transfers);
  EXPECT_EQ(again.str(), first.str());
}

TEST(Capture, MalformedLinesAreNamed) {
  for (const auto& [text, expect] :
       std::vector<std::pair<std::string, std::string>>{{"0.1 1 > 1A\n0.2 1 < 1A 0G\n", "capture:2: '0G' is not a hex byte"},
                                                        {"0.1 1 ? 1A\n", "capture:1: want"},
                                                        {"0.2 1 > 1A\n0.1 1 > 1A\n", "capture:2: time goes backwards"},
                                                        {"0.1 0 > 1A\n", "capture:1: axis 0 is not 1..16"},
                                                        {"# comment\n0.1 1 >\n", "capture:2: no bytes"}}) {
    std::stringstream s(text);
    try {
      readCapture(s, "capture");
      FAIL() << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
    }
  }
}
