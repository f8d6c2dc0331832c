// SPDX-License-Identifier: Apache-2.0
#include "encoder/Capture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <stdexcept>

#include "util/Error.hpp"

namespace wb::encoder {

std::vector<Transfer> readCapture(std::istream& in, const std::string& name) {
  std::vector<Transfer> out;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty() || line[0] == '#' || line == "\r") continue;
    std::istringstream s(line);
    Transfer t;
    std::string dir;
    if (!(s >> t.time >> t.axis >> dir) || (dir != ">" && dir != "<"))
      throw Error(name + ":" + std::to_string(lineNo), {}, std::string("want '<time s> <axis> <'>' or '<'> <hex bytes>'"));
    if (t.axis < 1 || t.axis > 16)
      throw Error(name + ":" + std::to_string(lineNo), {}, std::string("axis " + std::to_string(t.axis) + " is not 1..16"));
    if (!out.empty() && t.time < out.back().time)
      throw Error(name + ":" + std::to_string(lineNo), {}, std::string("time goes backwards"));
    t.request = dir == ">";
    std::string hex;
    while (s >> hex) {
      char* end = nullptr;
      const unsigned long v = std::strtoul(hex.c_str(), &end, 16);
      if (*end != 0 || hex.size() > 2 || v > 0xFF)
        throw Error(name + ":" + std::to_string(lineNo), {}, std::string("'" + hex + "' is not a hex byte"));
      t.bytes.push_back(static_cast<std::uint8_t>(v));
    }
    if (t.bytes.empty()) throw Error(name + ":" + std::to_string(lineNo), {}, std::string("no bytes"));
    out.push_back(std::move(t));
  }
  return out;
}

void writeCapture(std::ostream& out, const std::vector<Transfer>& ts) {
  out << "# RV-2F encoder bus capture: <time s> <axis> <'>' request | '<' received> <hex bytes>\n";
  char buf[32];
  for (const auto& t : ts) {
    std::snprintf(buf, sizeof buf, "%.6f %d %c", t.time, t.axis, t.request ? '>' : '<');
    out << buf;
    for (std::uint8_t b : t.bytes) {
      std::snprintf(buf, sizeof buf, " %02X", b);
      out << buf;
    }
    out << "\n";
  }
}

GeneratedCapture generateCapture(const GeneratorOptions& o) {
  if (o.axes < 1 || o.axes > 16 || !(o.duration > 0) || !(o.requestRate > 0) || o.requestRate * o.byteTime * kPulseFrameSize >= 1)
    throw std::invalid_argument("encoder capture: want 1..16 axes, a duration > 0 and a request rate the bus can carry");
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::uniform_int_distribution<int> byte(0, 255), burst(1, 12);
  GeneratedCapture g;
  g.truth.resize(static_cast<std::size_t>(o.axes));
  g.zero.resize(static_cast<std::size_t>(o.axes));
  std::vector<std::uint8_t> counters(static_cast<std::size_t>(o.axes), 0);
  const double period = 1.0 / o.requestRate;
  const auto n = static_cast<long>(std::floor(o.duration / period));
  auto countAt = [&](int axis, double t) {
    // Each axis turns back and forth: a sine of its own frequency, peak speed turnsPerSecond.
    const double f = 0.5 + 0.25 * axis;
    const double turns = o.turnsPerSecond / (2 * M_PI * f) * std::sin(2 * M_PI * f * t) + 0.37 * axis;
    const double c = std::fmod(turns * kCountRange, static_cast<double>(kCountRange));
    return static_cast<std::uint32_t>(std::lround(c < 0 ? c + kCountRange : c)) % kCountRange;
  };
  for (int a = 0; a < o.axes; ++a) g.zero[static_cast<std::size_t>(a)] = countAt(a + 1, 0);
  for (long k = 0; k < n; ++k)
    for (int a = 1; a <= o.axes; ++a) {
      // The buses run side by side, each offset a little so that lines interleave.
      const double t = k * period + (a - 1) * period / o.axes;
      g.transfers.push_back({t, a, true, {kCommandPulse}});
      if (u01(rng) < o.silenceRate) continue;
      PulseReply r;
      r.count = countAt(a, t + o.byteTime);
      r.timer = static_cast<std::uint8_t>(k & 0xFF);
      auto& c = counters[static_cast<std::size_t>(a - 1)];
      c = static_cast<std::uint8_t>(c + 4);
      r.counter = c;
      const auto f = encodePulse(r);
      std::vector<std::uint8_t> bytes(f.begin(), f.end());
      bool intact = true;
      if (u01(rng) < o.corruptRate) {
        const int at = byte(rng) % static_cast<int>(bytes.size());
        bytes[static_cast<std::size_t>(at)] ^= static_cast<std::uint8_t>(1 + byte(rng) % 255);
        intact = false;
      }
      if (u01(rng) < o.dropRate) {
        bytes.erase(bytes.begin() + byte(rng) % static_cast<int>(bytes.size()));
        intact = false;
      }
      if (u01(rng) < o.garbageRate)
        for (int b = burst(rng); b > 0; --b) bytes.insert(bytes.begin(), static_cast<std::uint8_t>(byte(rng)));
      g.transfers.push_back({t + (1 + static_cast<double>(bytes.size())) * o.byteTime, a, false, bytes});
      if (intact) g.truth[static_cast<std::size_t>(a - 1)].push_back(r.count);
    }
  std::stable_sort(g.transfers.begin(), g.transfers.end(), [](const Transfer& x, const Transfer& y) { return x.time < y.time; });
  return g;
}

std::vector<AxisReplay> replay(const std::vector<Transfer>& ts, int axes, double replyTimeout) {
  std::vector<StreamParser> parsers(static_cast<std::size_t>(axes));
  std::vector<TurnCounter> turns(static_cast<std::size_t>(axes));
  std::vector<AxisReplay> out(static_cast<std::size_t>(axes));
  for (const auto& t : ts) {
    if (t.axis < 1 || t.axis > axes) continue;
    const auto i = static_cast<std::size_t>(t.axis - 1);
    auto& p = parsers[i];
    p.poll(t.time);
    if (t.request) {
      p.expect(t.bytes[0], t.time + replyTimeout);
      continue;
    }
    p.feed(t.bytes.data(), t.bytes.size(), t.time);
    ParsedFrame f;
    while (p.next(f)) {
      if (f.command != kCommandPulse) continue;
      out[i].time.push_back(f.time);
      out[i].count.push_back(f.pulse.count);
      out[i].absolute.push_back(turns[i].update(f.pulse.count));
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    parsers[i].poll(1e300);
    out[i].counters = parsers[i].counters();
    if (out[i].time.size() > 1)
      out[i].rate = static_cast<double>(out[i].absolute.back() - out[i].absolute.front()) /
                    (out[i].time.back() - out[i].time.front());
  }
  return out;
}

}  // namespace wb::encoder
