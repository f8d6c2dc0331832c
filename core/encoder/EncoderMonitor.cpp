// SPDX-License-Identifier: Apache-2.0
#include "encoder/EncoderMonitor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <poll.h>

#include "encoder/SerialPort.hpp"

namespace wb::encoder {

namespace {
double nowS() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
void sleepUntil(double t) {
  std::this_thread::sleep_until(std::chrono::steady_clock::time_point(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(t))));
}
}  // namespace

struct EncoderMonitor::Axis {
  StreamParser parser;
  TurnCounter turns;
  AxisReading reading;
  double lastAngle = 0, lastTime = -1;
  std::unique_ptr<SerialPort> port;
};

EncoderMonitor::EncoderMonitor() = default;
EncoderMonitor::~EncoderMonitor() { stop(); }

std::vector<AxisScale> scalesOf(const model::RobotModel& m) {
  std::vector<AxisScale> s;
  for (const auto& j : m.joints) s.push_back({j.countsPerJointTurn(), j.revolute(), !j.encoder.has_value()});
  return s;
}

bool EncoderMonitor::start(MonitorSource src, std::vector<AxisScale> scales, std::string& error) {
  stop();
  const int n = src.kind == MonitorSource::Kind::Serial ? static_cast<int>(src.devices.size()) : src.axes;
  if (n < 1 || n > kMaxAxes) {
    error = "encoder monitor: " + std::to_string(n) + " axes (1.." + std::to_string(kMaxAxes) + ")";
    return false;
  }
  if (src.kind == MonitorSource::Kind::Replay) {
    if (src.capture.empty()) {
      error = "encoder monitor: the capture holds no transfers";
      return false;
    }
    if (!(src.speed > 0)) {
      error = "encoder monitor: the replay speed must be > 0";
      return false;
    }
  }
  std::vector<Axis> axes(static_cast<std::size_t>(n));
  if (src.kind == MonitorSource::Kind::Serial) {
    if (!(src.requestPeriod > 0) || !(src.replyTimeout > 0)) {
      error = "encoder monitor: the request period and reply timeout must be > 0 s";
      return false;
    }
    for (std::size_t i = 0; i < axes.size(); ++i) {
      axes[i].port = std::make_unique<SerialPort>();
      std::string e;
      if (!axes[i].port->open(src.devices[i], src.baud, e)) {
        error = "axis " + std::to_string(i + 1) + ": " + e;
        return false;
      }
    }
  }
  scales.resize(static_cast<std::size_t>(n));
  for (auto& s : scales)
    if (!(s.countsPerJointTurn > 0)) s = {static_cast<double>(kCountRange), true, true};
  src_ = std::move(src);
  scales_ = std::move(scales);
  axes_ = std::move(axes);
  stop_ = false;
  publish(0, false);
  thread_ = std::thread([this] { src_.kind == MonitorSource::Kind::Serial ? runSerial() : runReplay(); });
  return true;
}

void EncoderMonitor::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  for (auto& a : axes_)
    if (a.port) a.port->close();
}

void EncoderMonitor::take(std::size_t i, const ParsedFrame& f) {
  Axis& a = axes_[i];
  if (f.command == kCommandId) {
    a.reading.id = f.id.id;
    a.reading.haveId = true;
    return;
  }
  const AxisScale& s = scales_[i];
  a.reading.valid = true;
  a.reading.time = f.time;
  a.reading.count = f.pulse.count;
  a.reading.absolute = a.turns.update(f.pulse.count);
  a.reading.angle = static_cast<double>(a.reading.absolute) / s.countsPerJointTurn * (s.revolute ? 2 * M_PI : 1.0);
  if (a.lastTime >= 0 && f.time > a.lastTime) {
    const double inst = (a.reading.angle - a.lastAngle) / (f.time - a.lastTime);
    const double k = 1 - std::exp(-(f.time - a.lastTime) / 0.02);
    a.reading.rate += k * (inst - a.reading.rate);
  }
  a.lastAngle = a.reading.angle;
  a.lastTime = f.time;
}

void EncoderMonitor::publish(double now, bool finished, const std::string& error) {
  Snapshot s;
  s.axes = static_cast<int>(axes_.size());
  s.time = now;
  s.running = !finished && error.empty();
  s.finished = finished;
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    s.axis[i] = axes_[i].reading;
    s.axis[i].counters = axes_[i].parser.counters();
  }
  std::strncpy(s.error, error.c_str(), sizeof s.error - 1);
  out_.publish(s);
}

void EncoderMonitor::runReplay() {
  const auto& ts = src_.capture;
  const double t0 = nowS();
  const double first = ts.front().time;
  double base = 0;  // capture time of this pass's start, for loops
  std::size_t k = 0;
  double lastPublish = -1;
  while (!stop_) {
    const double elapsed = (nowS() - t0) * src_.speed;
    // Everything due by now, in order.
    while (k < ts.size() && ts[k].time - first + base <= elapsed) {
      const Transfer& t = ts[k++];
      if (t.axis < 1 || t.axis > static_cast<int>(axes_.size())) continue;
      Axis& a = axes_[static_cast<std::size_t>(t.axis - 1)];
      const double at = t.time - first + base;
      a.parser.poll(at);
      if (t.request) {
        ++a.reading.requests;
        a.parser.expect(t.bytes.empty() ? kCommandPulse : t.bytes[0], at + src_.replyTimeout);
        continue;
      }
      a.parser.feed(t.bytes.data(), t.bytes.size(), at);
      ParsedFrame f;
      while (a.parser.next(f)) take(static_cast<std::size_t>(t.axis - 1), f);
    }
    if (k == ts.size()) {
      if (!src_.loop) {
        for (auto& a : axes_) a.parser.poll(1e300);
        publish(elapsed, true);
        return;
      }
      base += ts.back().time - first + 1e-3;
      k = 0;
      for (auto& a : axes_) a.turns = TurnCounter{}, a.lastTime = -1;  // a new pass counts from its own first frame
    }
    if (elapsed - lastPublish >= 2e-3) {
      publish(elapsed, false);
      lastPublish = elapsed;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  publish((nowS() - t0) * src_.speed, false);
}

void EncoderMonitor::runSerial() {
  const double t0 = nowS();
  const std::size_t n = axes_.size();
  std::vector<pollfd> fds(n);
  std::uint8_t buf[256];
  double next = t0, lastPublish = -1;
  long round = 0;
  std::vector<bool> done(n, false);
  while (!stop_) {
    sleepUntil(next);
    next += src_.requestPeriod;
    const double start = nowS();
    if (start > next) next = start + src_.requestPeriod;  // fell behind: rejoin, do not burst
    // One request on every bus, then the replies. The ID at the start, and again every 50th
    // round while an axis has not answered it (a reply lost under load is not the last word).
    bool idMissing = false;
    for (const Axis& a : axes_) idMissing = idMissing || !a.reading.haveId;
    const std::uint8_t cmd = idMissing && round % 50 == 0 ? kCommandId : kCommandPulse;
    ++round;
    for (std::size_t i = 0; i < n; ++i) {
      Axis& a = axes_[i];
      a.parser.poll(start - t0);
      a.parser.expect(cmd, start - t0 + src_.replyTimeout);
      ++a.reading.requests;
      if (!a.port->write(&cmd, 1)) {
        publish(start - t0, false, "axis " + std::to_string(i + 1) + ": cannot write to " + a.port->device());
        return;
      }
    }
    const double deadline = start + src_.replyTimeout;
    done.assign(n, false);
    std::size_t remaining = n;
    while (remaining > 0 && !stop_) {
      const double left = deadline - nowS();
      if (left <= 0) break;
      for (std::size_t i = 0; i < n; ++i) fds[i] = {axes_[i].port->fd(), static_cast<short>(done[i] ? 0 : POLLIN), 0};
      timespec ts{0, static_cast<long>(left * 1e9)};
      if (::ppoll(fds.data(), fds.size(), &ts, nullptr) <= 0) break;
      const double at = nowS() - t0;
      for (std::size_t i = 0; i < n; ++i) {
        if (!(fds[i].revents & POLLIN)) continue;
        const long got = axes_[i].port->read(buf, sizeof buf, 0);
        if (got < 0) {
          publish(at, false,
                  "axis " + std::to_string(i + 1) + ": " + axes_[i].port->device() + " stopped answering (read error)");
          return;
        }
        axes_[i].parser.feed(buf, static_cast<std::size_t>(got), at);
        ParsedFrame f;
        while (axes_[i].parser.next(f)) {
          take(i, f);
          if (!done[i]) done[i] = true, --remaining;
        }
      }
    }
    const double now = nowS() - t0;
    for (auto& a : axes_) a.parser.poll(std::max(now, deadline - t0));
    if (now - lastPublish >= 2e-3) {
      publish(now, false);
      lastPublish = now;
    }
  }
  publish(nowS() - t0, false);
}

}  // namespace wb::encoder
