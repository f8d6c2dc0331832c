// SPDX-License-Identifier: Apache-2.0
// The encoder buses read live: the serial port's messages for wrong devices, a whole
// monitor against emulated encoders behind pseudo-terminals (the same termios2 path a USB
// RS-485 adapter takes), and a replay through the monitor that ends at the true counts.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fcntl.h>
#include <poll.h>
#include <thread>
#include <unistd.h>

#include "encoder/EncoderMonitor.hpp"
#include "encoder/SerialPort.hpp"
#include "model/RobotLoader.hpp"

using namespace wb::encoder;

namespace {

TEST(SerialPort, WrongDevicesAreNamed) {
  SerialPort p;
  std::string err;
  EXPECT_FALSE(p.open("/dev/ttyNOSUCH7", 2500000, err));
  EXPECT_NE(err.find("/dev/ttyNOSUCH7"), std::string::npos) << err;
  EXPECT_NE(err.find("no such device"), std::string::npos) << err;
  EXPECT_FALSE(p.open("/tmp", 2500000, err));
  EXPECT_NE(err.find("not a character device"), std::string::npos) << err;
  EXPECT_FALSE(p.open("/dev/null", 2500000, err));
  EXPECT_NE(err.find("not a serial port"), std::string::npos) << err;
  EXPECT_FALSE(p.open("/dev/null", 0, err));
  EXPECT_NE(err.find("bit rate"), std::string::npos) << err;
  EXPECT_FALSE(p.isOpen());
}

/// Encoders behind pseudo-terminals: each answers 0x92 with its ID and 0x1A with a pulse
/// frame whose count moves by `step` per request from `start` (wrapping at 2^26).
class EmulatedEncoders {
 public:
  explicit EmulatedEncoders(int n, std::uint32_t start, std::int32_t step) {
    for (int i = 0; i < n; ++i) {
      const int m = posix_openpt(O_RDWR | O_NOCTTY);
      if (m < 0 || grantpt(m) != 0 || unlockpt(m) != 0) continue;
      masters_.push_back(m);
      names_.push_back(ptsname(m));
    }
    thread_ = std::thread([this, start, step] {
      std::vector<std::uint32_t> count(masters_.size(), start);
      std::vector<std::uint8_t> frameNo(masters_.size(), 0);
      while (!stop_) {
        std::vector<pollfd> fds;
        for (int m : masters_) fds.push_back({m, POLLIN, 0});
        if (poll(fds.data(), fds.size(), 20) <= 0) continue;
        for (std::size_t i = 0; i < fds.size(); ++i) {
          if (!(fds[i].revents & POLLIN)) continue;
          std::uint8_t req[64];
          const ssize_t n = read(masters_[i], req, sizeof req);
          for (ssize_t k = 0; k < n; ++k) {
            if (req[k] == kCommandId) {
              const auto f = encodeId({static_cast<std::uint16_t>(0x4100 + i)});
              (void)!write(masters_[i], f.data(), f.size());
            } else if (req[k] == kCommandPulse) {
              PulseReply r;
              r.count = count[i];
              r.counter = frameNo[i];
              frameNo[i] = static_cast<std::uint8_t>(frameNo[i] + 4);
              const auto f = encodePulse(r);
              (void)!write(masters_[i], f.data(), f.size());
              count[i] = static_cast<std::uint32_t>((static_cast<std::int64_t>(count[i]) + step + kCountRange) % kCountRange);
              ++answered_;
            }
          }
        }
      }
    });
  }
  ~EmulatedEncoders() {
    stop_ = true;
    thread_.join();
    for (int m : masters_) close(m);
  }
  const std::vector<std::string>& devices() const { return names_; }
  long answered() const { return answered_; }

 private:
  std::vector<int> masters_;
  std::vector<std::string> names_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<long> answered_{0};
};

TEST(EncoderMonitorLive, ReadsEncodersBehindSerialPortsAcrossTheWrap) {
  const std::uint32_t start = kCountRange - 20000;  // wraps after 40 requests of +500
  EmulatedEncoders enc(2, start, 500);
  if (enc.devices().size() != 2u) GTEST_SKIP() << "no pseudo-terminals here (/dev/ptmx)";
  EncoderMonitor mon;
  MonitorSource src;
  src.kind = MonitorSource::Kind::Serial;
  src.devices = enc.devices();
  src.replyTimeout = 5e-3;  // a pty answers through a thread, not in microseconds
  src.requestPeriod = 1e-3;
  std::vector<AxisScale> scales{{4096.0 * 100, true, false}, {4096.0 * 100, true, false}};
  std::string err;
  ASSERT_TRUE(mon.start(src, scales, err)) << err;
  Snapshot s;
  for (int k = 0; k < 400 && !(s.axis[0].absolute > 60 * 500 && s.axis[1].absolute > 60 * 500); ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    mon.snapshots().read(s);
  }
  mon.stop();
  mon.snapshots().read(s);
  ASSERT_EQ(s.axes, 2);
  for (int i = 0; i < 2; ++i) {
    const AxisReading& a = s.axis[static_cast<std::size_t>(i)];
    EXPECT_TRUE(a.valid);
    EXPECT_TRUE(a.haveId);
    EXPECT_EQ(a.id, 0x4100 + i);
    EXPECT_GT(a.absolute, 60 * 500) << "past the wrap";
    EXPECT_EQ(a.absolute % 500, 0) << "every step of 500 counted, none lost to the wrap";
    EXPECT_EQ(a.counters.badChecksum + a.counters.badFrame, 0u);
    EXPECT_GT(a.counters.good, 60u);
    EXPECT_NEAR(a.angle, a.absolute / (4096.0 * 100) * 2 * M_PI, 1e-12);
    EXPECT_GT(a.rate, 0);
    EXPECT_GE(a.requests, a.counters.good);
  }
  EXPECT_GT(enc.answered(), 120);
}

TEST(EncoderMonitorLive, AMissingPortOfAnyAxisStartsNothing) {
  EmulatedEncoders enc(1, 0, 1);
  if (enc.devices().empty()) GTEST_SKIP() << "no pseudo-terminals here (/dev/ptmx)";
  EncoderMonitor mon;
  MonitorSource src;
  src.kind = MonitorSource::Kind::Serial;
  src.devices = {enc.devices()[0], "/dev/ttyNOSUCH3"};
  std::string err;
  EXPECT_FALSE(mon.start(src, {}, err));
  EXPECT_NE(err.find("axis 2"), std::string::npos) << err;
  EXPECT_NE(err.find("/dev/ttyNOSUCH3"), std::string::npos) << err;
  EXPECT_FALSE(mon.running());
  src.devices.clear();
  EXPECT_FALSE(mon.start(src, {}, err));
  EXPECT_NE(err.find("0 axes"), std::string::npos) << err;
}

TEST(EncoderMonitorReplay, AFaultyCaptureEndsAtTheTrueCountsWithItsAngle) {
  GeneratorOptions g;
  g.axes = 3;
  g.duration = 0.2;
  g.garbageRate = 0.02;
  g.dropRate = 0.01;
  g.corruptRate = 0.01;
  g.silenceRate = 0.01;
  g.seed = 9;
  const GeneratedCapture cap = generateCapture(g);
  const auto offline = replay(cap.transfers, 3);
  EncoderMonitor mon;
  MonitorSource src;
  src.capture = cap.transfers;
  src.axes = 3;
  src.speed = 4;  // 50 ms of wall time
  const auto model = wb::model::loadRobot("rv2f");
  std::string err;
  ASSERT_TRUE(mon.start(src, scalesOf(model), err)) << err;
  Snapshot s;
  for (int k = 0; k < 500 && !s.finished; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    mon.snapshots().read(s);
  }
  ASSERT_TRUE(s.finished);
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    ASSERT_FALSE(offline[i].count.empty());
    EXPECT_EQ(s.axis[i].count, offline[i].count.back()) << "the same frames as the offline replay";
    EXPECT_EQ(s.axis[i].count, cap.truth[i].back());
    EXPECT_EQ(s.axis[i].absolute, offline[i].absolute.back());
    EXPECT_EQ(s.axis[i].counters.good, offline[i].counters.good);
    EXPECT_EQ(s.axis[i].counters.badChecksum, offline[i].counters.badChecksum);
    EXPECT_EQ(s.axis[i].counters.timedOut, offline[i].counters.timedOut);
    EXPECT_GT(s.axis[i].counters.badChecksum + s.axis[i].counters.badFrame + s.axis[i].counters.timedOut, 0u);
    // The RV-2F's file gives no encoder data: one 26-bit wrap is one joint turn.
    EXPECT_NEAR(s.axis[i].angle, static_cast<double>(s.axis[i].absolute) / kCountRange * 2 * M_PI, 1e-12);
  }
  std::string e2;
  src.capture.clear();
  EXPECT_FALSE(mon.start(src, {}, e2));
  EXPECT_NE(e2.find("no transfers"), std::string::npos);
}

}  // namespace
