// SPDX-License-Identifier: Apache-2.0
// Fuzz target of the MELFA packet decoder: N (default 10^6) random, truncated, oversized
// and mutated packets. Exit 1 on any packet that decodes but does not re-encode to the
// same bytes; a crash is a failure by itself. Usage: fuzz_melfa_packet [N] [seed]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "link/MelfaPacket.hpp"

int main(int argc, char** argv) {
  using namespace wb::link;
  const long n = argc > 1 ? std::atol(argv[1]) : 1000000;
  std::mt19937 rng(argc > 2 ? static_cast<unsigned>(std::atol(argv[2])) : 1u);
  MelfaPacket seedPacket;
  seedPacket.command = melfa::kMove;
  seedPacket.sendType = melfa::kJoint;
  seedPacket.recvType = melfa::kJoint;
  for (int i = 0; i < 6; ++i) seedPacket.dat.setJoint(i, 0.1f * static_cast<float>(i));
  std::vector<std::uint8_t> good(196), buf(512);
  encode(seedPacket, good.data());
  long ok = 0;
  for (long k = 0; k < n; ++k) {
    std::size_t len = 196;
    const unsigned mode = rng() % 5;
    if (mode == 0) {
      len = rng() % 512;
      for (std::size_t i = 0; i < len; ++i) buf[i] = static_cast<std::uint8_t>(rng());
    } else {
      std::memcpy(buf.data(), good.data(), 196);
      const int flips = 1 + static_cast<int>(rng() % 8);
      for (int j = 0; j < flips; ++j) buf[rng() % 196] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
      if (mode == 1) len = rng() % 400;
    }
    MelfaPacket p;
    if (decode(buf.data(), len, p) != DecodeStatus::Ok) continue;
    ++ok;
    std::uint8_t again[196];
    encode(p, again);
    if (std::memcmp(again, buf.data(), 196) != 0) {
      std::fprintf(stderr, "packet %ld decoded but re-encodes differently\n", k);
      return 1;
    }
  }
  std::printf("fuzz_melfa_packet: %ld packets, %ld decoded (all re-encode identically), %ld rejected\n", n, ok, n - ok);
  return 0;
}
