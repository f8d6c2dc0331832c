// SPDX-License-Identifier: Apache-2.0
#pragma once
// The encoder buses read live, on a thread of their own (never the engine's): either one
// serial port per axis, polled with the pulse-sum command about four times a millisecond
// (thesis appendix B), or a capture replayed at its own pace. Each axis's replies go
// through its stream parser and turn counter; the newest reading of every axis (count,
// absolute count, joint angle through the robot file's encoder resolution and gear ratio,
// rate, error counters) is published as a latest value for the panel to take.
#include <array>
#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "encoder/Capture.hpp"
#include "encoder/StreamParser.hpp"
#include "concurrency/LatestValue.hpp"
#include "model/RobotModel.hpp"

namespace wb::encoder {

constexpr int kMaxAxes = 8;

struct AxisReading {
  bool valid = false;         ///< a frame has come
  double time = 0;            ///< s since the start, of the newest frame
  std::uint32_t count = 0;    ///< IC, the raw 26-bit count
  std::int64_t absolute = 0;  ///< counts since the first reading, turns counted
  double angle = 0;           ///< rad (or m) since the first reading, at the joint
  double rate = 0;            ///< rad/s (filtered over about 20 ms)
  std::uint16_t id = 0;
  bool haveId = false;
  std::uint64_t requests = 0;
  ParserCounters counters;
};

struct Snapshot {
  int axes = 0;
  double time = 0;  ///< s since the start
  bool running = false;
  bool finished = false;  ///< a replay that reached its end
  std::array<AxisReading, kMaxAxes> axis{};
  char error[200] = {};  ///< why the source stopped, when it did
};

/// Counts per joint revolution for each axis, from a robot file (see model::Joint::encoder).
struct AxisScale {
  double countsPerJointTurn = 0;
  bool revolute = true;
  bool assumed = true;  ///< the robot file gives no encoder resolution
};
std::vector<AxisScale> scalesOf(const model::RobotModel& m);

struct MonitorSource {
  enum class Kind { Replay, Serial } kind = Kind::Replay;
  // Replay
  std::vector<Transfer> capture;
  int axes = 6;
  double speed = 1.0;  ///< 1 = the capture's own pace
  bool loop = false;
  // Serial: one device per axis, in axis order
  std::vector<std::string> devices;
  int baud = 2500000;
  double requestPeriod = 250e-6;  ///< s between pulse-sum requests on each bus
  double replyTimeout = 200e-6;   ///< s
};

class EncoderMonitor {
 public:
  EncoderMonitor();
  ~EncoderMonitor();
  /// Opens the source (every serial port, or checks the capture) and starts the thread;
  /// false with `error` naming what is wrong, nothing started.
  [[nodiscard]] bool start(MonitorSource src, std::vector<AxisScale> scales, std::string& error);
  void stop();
  bool running() const { return thread_.joinable(); }
  concurrency::LatestValue<Snapshot>& snapshots() { return out_; }

 private:
  struct Axis;
  void runReplay();
  void runSerial();
  void take(std::size_t axis, const ParsedFrame& f);
  void publish(double now, bool finished, const std::string& error = {});

  MonitorSource src_;
  std::vector<AxisScale> scales_;
  std::vector<Axis> axes_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  concurrency::LatestValue<Snapshot> out_;
};

}  // namespace wb::encoder
