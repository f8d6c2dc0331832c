// SPDX-License-Identifier: Apache-2.0
#pragma once
// Captured encoder-bus traffic, as text so that a capture can be read and edited by hand:
// one line per transfer,
//     <time in s> <axis from 1> <direction> <bytes in hex>
// with direction '>' for the master's request and '<' for the bytes the master received,
// e.g.
//     0.000250 1 > 1A
//     0.000298 1 < 1A 01 34 12 05 AB 00 00 07 10 9F
// Lines starting with '#' are comments. A received line may hold any bytes (a partial
// frame, garbage): the replay hands them to the axis's stream parser as they are.
// The generator writes realistic captures: each axis's bus polled about four times a
// millisecond (thesis appendix B), the encoder following a motion, with optional garbage,
// dropped and corrupted bytes and unanswered requests.
#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "encoder/StreamParser.hpp"

namespace wb::encoder {

struct Transfer {
  double time = 0;
  int axis = 1;
  bool request = false;
  std::vector<std::uint8_t> bytes;
};

/// Throws wb::Error naming the source, the line and what is wrong.
std::vector<Transfer> readCapture(std::istream& in, const std::string& name);
void writeCapture(std::ostream& out, const std::vector<Transfer>& t);

struct GeneratorOptions {
  int axes = 6;
  double duration = 1.0;        ///< s
  double requestRate = 4000;    ///< requests per second and bus
  double byteTime = 4e-6;       ///< s per byte at 2.5 Mbit/s 8N1
  double turnsPerSecond = 0.7;  ///< peak motor speed of the motion (a sine per axis)
  double garbageRate = 0.0;     ///< share of replies preceded by a burst of garbage
  double dropRate = 0.0;        ///< share of replies losing one byte
  double corruptRate = 0.0;     ///< share of replies with one byte changed
  double silenceRate = 0.0;     ///< share of requests never answered
  unsigned seed = 1;
};

struct GeneratedCapture {
  std::vector<Transfer> transfers;
  /// Per axis, the true count after each answered request (for checking a replay).
  std::vector<std::vector<std::uint32_t>> truth;
  std::vector<std::uint32_t> zero;  ///< per axis, the count at t = 0
};
GeneratedCapture generateCapture(const GeneratorOptions& o);

struct AxisReplay {
  ParserCounters counters;
  std::vector<double> time;
  std::vector<std::uint32_t> count;
  std::vector<std::int64_t> absolute;  ///< turns counted, relative to the first reading
  double rate = 0;                     ///< counts per second over the capture (last - first) / duration
};
/// Replay through one stream parser and turn counter per axis; `replyTimeout` [s] after a
/// request counts it as timed out when no frame came.
std::vector<AxisReplay> replay(const std::vector<Transfer>& t, int axes, double replyTimeout = 200e-6);

}  // namespace wb::encoder
