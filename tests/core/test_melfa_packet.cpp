// SPDX-License-Identifier: Apache-2.0
// The MELFA Mxt packet codec against hand-built byte arrays, field by field, and a fuzz
// pass of random, truncated, oversized and type-confused packets.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "link/MelfaPacket.hpp"

using namespace wb::link;

namespace {
// Independent little-endian writers for the expected bytes.
void le16(std::vector<std::uint8_t>& b, std::size_t off, std::uint16_t v) {
  b[off] = v & 0xFF;
  b[off + 1] = v >> 8;
}
void le32(std::vector<std::uint8_t>& b, std::size_t off, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[off + i] = (v >> (8 * i)) & 0xFF;
}
std::uint32_t bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

MelfaPacket samplePacket() {
  MelfaPacket p;
  p.command = melfa::kMove;
  p.sendType = melfa::kJoint;
  p.recvType = melfa::kFbJoint;
  p.reserve = 0x0102;
  for (int i = 0; i < 8; ++i) p.dat.setJoint(i, 0.125f * static_cast<float>(i + 1));
  p.sendIoType = melfa::kIoOutput;
  p.recvIoType = melfa::kIoInput;
  p.bitTop = 0x1234;
  p.bitMask = 0xFF00;
  p.ioData = 0xA55A;
  p.tCount = 0xBEEF;
  p.cCount = 0x01020304u;
  p.monitor[0].type = melfa::kCmdCurrent;
  p.monitor[0].reserve = 7;
  for (int i = 0; i < 8; ++i) p.monitor[0].dat.setPulse(i, -1000 * (i + 1));
  p.monitor[1].type = melfa::kPose;
  p.monitor[1].reserve = 9;
  for (int i = 0; i < 8; ++i) p.monitor[1].dat.setPoseValue(i, 10.5f + static_cast<float>(i));
  p.monitor[1].dat.setSflg(0, 0xDEADBEEFu);
  p.monitor[1].dat.setSflg(1, 0x00000007u);
  p.monitor[2].type = melfa::kFbCurrent;
  p.monitor[2].reserve = 11;
  for (int i = 0; i < 8; ++i) p.monitor[2].dat.setPulse(i, 0x7FFFFFF0 + i);
  return p;
}

std::vector<std::uint8_t> sampleBytes() {
  std::vector<std::uint8_t> b(196, 0);
  le16(b, 0, 1);
  le16(b, 2, 2);
  le16(b, 4, 8);
  le16(b, 6, 0x0102);
  for (int i = 0; i < 8; ++i) le32(b, 8 + 4 * i, bits(0.125f * static_cast<float>(i + 1)));
  le16(b, 48, 1);
  le16(b, 50, 2);
  le16(b, 52, 0x1234);
  le16(b, 54, 0xFF00);
  le16(b, 56, 0xA55A);
  le16(b, 58, 0xBEEF);
  le32(b, 60, 0x01020304u);
  le16(b, 64, 10);
  le16(b, 66, 7);
  for (int i = 0; i < 8; ++i) le32(b, 68 + 4 * i, static_cast<std::uint32_t>(-1000 * (i + 1)));
  le16(b, 108, 1);
  le16(b, 110, 9);
  for (int i = 0; i < 8; ++i) le32(b, 112 + 4 * i, bits(10.5f + static_cast<float>(i)));
  le32(b, 112 + 32, 0xDEADBEEFu);
  le32(b, 112 + 36, 7);
  le16(b, 152, 11);
  le16(b, 154, 11);
  for (int i = 0; i < 8; ++i) le32(b, 156 + 4 * i, static_cast<std::uint32_t>(0x7FFFFFF0 + i));
  return b;
}
}  // namespace

TEST(MelfaPacket, EncodesEveryFieldAtItsOffset) {
  std::uint8_t out[196];
  std::memset(out, 0xCC, sizeof out);
  encode(samplePacket(), out);
  const auto expected = sampleBytes();
  for (std::size_t i = 0; i < 196; ++i) EXPECT_EQ(out[i], expected[i]) << "byte " << i;
}

TEST(MelfaPacket, DecodesEveryField) {
  const auto b = sampleBytes();
  MelfaPacket p;
  ASSERT_EQ(decode(b.data(), b.size(), p), DecodeStatus::Ok);
  EXPECT_EQ(p.command, 1);
  EXPECT_EQ(p.sendType, 2);
  EXPECT_EQ(p.recvType, 8);
  EXPECT_EQ(p.reserve, 0x0102);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(p.dat.joint(i), 0.125f * static_cast<float>(i + 1));
  EXPECT_EQ(p.sendIoType, 1);
  EXPECT_EQ(p.recvIoType, 2);
  EXPECT_EQ(p.bitTop, 0x1234);
  EXPECT_EQ(p.bitMask, 0xFF00);
  EXPECT_EQ(p.ioData, 0xA55A);
  EXPECT_EQ(p.tCount, 0xBEEF);
  EXPECT_EQ(p.cCount, 0x01020304u);
  EXPECT_EQ(p.monitor[0].type, 10);
  EXPECT_EQ(p.monitor[0].reserve, 7);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(p.monitor[0].dat.pulse(i), -1000 * (i + 1));
  EXPECT_EQ(p.monitor[1].type, 1);
  EXPECT_EQ(p.monitor[1].reserve, 9);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(p.monitor[1].dat.poseValue(i), 10.5f + static_cast<float>(i));
  EXPECT_EQ(p.monitor[1].dat.sflg(0), 0xDEADBEEFu);
  EXPECT_EQ(p.monitor[1].dat.sflg(1), 7u);
  EXPECT_EQ(p.monitor[2].type, 11);
  EXPECT_EQ(p.monitor[2].reserve, 11);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(p.monitor[2].dat.pulse(i), 0x7FFFFFF0 + i);
}

TEST(MelfaPacket, RejectsMalformedAndLeavesTheOutputAlone) {
  auto b = sampleBytes();
  MelfaPacket keep;
  keep.cCount = 42;
  EXPECT_EQ(decode(b.data(), 195, keep), DecodeStatus::WrongSize);
  std::vector<std::uint8_t> big(b);
  big.push_back(0);
  EXPECT_EQ(decode(big.data(), big.size(), keep), DecodeStatus::WrongSize);
  EXPECT_EQ(decode(nullptr, 196, keep), DecodeStatus::WrongSize);
  auto bad = b;
  le16(bad, 0, 2);
  EXPECT_EQ(decode(bad.data(), 196, keep), DecodeStatus::BadCommand);
  bad = b;
  le16(bad, 4, 12);
  EXPECT_EQ(decode(bad.data(), 196, keep), DecodeStatus::BadType);
  bad = b;
  le16(bad, 50, 3);
  EXPECT_EQ(decode(bad.data(), 196, keep), DecodeStatus::BadType);
  bad = b;
  le32(bad, 8 + 12, bits(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_EQ(decode(bad.data(), 196, keep), DecodeStatus::NonFinite);
  bad = b;
  le32(bad, 112 + 4, bits(std::numeric_limits<float>::infinity()));  // POSE monitor slot
  EXPECT_EQ(decode(bad.data(), 196, keep), DecodeStatus::NonFinite);
  EXPECT_EQ(keep.cCount, 42u);
  // NaN bits in a PULSE block are just integers: fine.
  bad = b;
  le32(bad, 68, 0x7FC00000u);
  EXPECT_EQ(decode(bad.data(), 196, keep), DecodeStatus::Ok);
}

TEST(MelfaPacket, RoundTripsRandomValidPackets) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> f(-10, 10);
  for (int k = 0; k < 1000; ++k) {
    MelfaPacket p;
    p.command = (k % 3 == 0) ? melfa::kNull : (k % 3 == 1 ? melfa::kMove : melfa::kEnd);
    p.sendType = melfa::kJoint;
    p.recvType = static_cast<std::uint16_t>(rng() % 12);
    for (int i = 0; i < 8; ++i) p.dat.setJoint(i, f(rng));
    p.cCount = rng();
    p.tCount = static_cast<std::uint16_t>(rng());
    std::uint8_t buf[196];
    encode(p, buf);
    MelfaPacket q;
    ASSERT_EQ(decode(buf, 196, q), DecodeStatus::Ok);
    std::uint8_t again[196];
    encode(q, again);
    ASSERT_EQ(std::memcmp(buf, again, 196), 0);
  }
}

// >= 1e5 hostile inputs: random bytes, truncations, oversize, valid packets with one field
// confused. No crash; whatever decodes Ok re-encodes to the same bytes.
TEST(MelfaPacket, FuzzHundredThousandPackets) {
  std::mt19937 rng(2026);
  const auto good = sampleBytes();
  std::vector<std::uint8_t> buf(400);
  int ok = 0, rejected = 0;
  for (int k = 0; k < 100000; ++k) {
    std::size_t len = 196;
    switch (k % 4) {
      case 0:  // random bytes, random length
        len = rng() % 400;
        for (std::size_t i = 0; i < len; ++i) buf[i] = static_cast<std::uint8_t>(rng());
        break;
      case 1:  // truncated or oversized valid packet
        std::copy(good.begin(), good.end(), buf.begin());
        len = (rng() % 2) ? rng() % 196 : 197 + rng() % 200;
        break;
      case 2: {  // one 16-bit type field confused
        std::copy(good.begin(), good.end(), buf.begin());
        static const std::size_t fields[] = {0, 2, 4, 48, 50, 64, 108, 152};
        const std::size_t off = fields[rng() % 8];
        const auto v = static_cast<std::uint16_t>(rng());
        buf[off] = v & 0xFF;
        buf[off + 1] = v >> 8;
        break;
      }
      default:  // random byte flips
        std::copy(good.begin(), good.end(), buf.begin());
        for (int j = 0; j < 4; ++j) buf[rng() % 196] = static_cast<std::uint8_t>(rng());
    }
    MelfaPacket p;
    if (decode(buf.data(), len, p) == DecodeStatus::Ok) {
      ++ok;
      std::uint8_t again[196];
      encode(p, again);
      ASSERT_EQ(len, 196u);
      ASSERT_EQ(std::memcmp(buf.data(), again, 196), 0);
    } else {
      ++rejected;
    }
  }
  EXPECT_GT(ok, 1000);
  EXPECT_GT(rejected, 50000);
}
