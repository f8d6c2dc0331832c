// SPDX-License-Identifier: Apache-2.0
#include "EncoderCommands.hpp"

#include <fstream>
#include <iomanip>
#include <sstream>

#include "encoder/Capture.hpp"
#include "encoder/EncoderMonitor.hpp"
#include "model/ModelError.hpp"
#include "model/RobotLoader.hpp"

#include <chrono>
#include <thread>

namespace wb::cli {
namespace {

using nlohmann::json;

struct GenerateArgs {
  encoder::GeneratorOptions o;
  std::string out;
};

void runGenerate(const Output& out, const GenerateArgs& a) {
  encoder::GeneratedCapture g;
  try {
    g = encoder::generateCapture(a.o);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  std::ofstream f(a.out);
  encoder::writeCapture(f, g.transfers);
  if (!f) throw UsageError("--out: " + a.out + ": cannot be written");
  std::size_t requests = 0;
  for (const auto& t : g.transfers) requests += t.request;
  std::ostringstream t;
  t << g.transfers.size() << " transfers (" << requests << " requests) on " << a.o.axes << " buses over " << a.o.duration
    << " s written to " << a.out << "\n";
  emit(out,
       {{"command", "encoder generate"},
        {"file", a.out},
        {"transfers", g.transfers.size()},
        {"requests", requests},
        {"axes", a.o.axes}},
       t.str());
}

struct ReplayArgs {
  std::string file;
  int axes = 6;
  double timeoutUs = 200;
};

void runReplay(const Output& out, const ReplayArgs& a) {
  std::ifstream in(a.file);
  if (!in) throw UsageError(a.file + ": cannot be read");
  std::vector<encoder::Transfer> ts;
  try {
    ts = encoder::readCapture(in, a.file);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  const auto axes = encoder::replay(ts, a.axes, a.timeoutUs * 1e-6);
  json list = json::array();
  std::ostringstream t;
  t << "axis    frames   bad check   bad frame   skipped B   timed out   last IC      turns counted   counts/s\n";
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const auto& r = axes[i];
    const double turns = r.absolute.empty() ? 0 : static_cast<double>(r.absolute.back()) / encoder::kCountRange;
    list.push_back({{"axis", i + 1},
                    {"good", r.counters.good},
                    {"bad_checksum", r.counters.badChecksum},
                    {"bad_frame", r.counters.badFrame},
                    {"skipped_bytes", r.counters.skippedBytes},
                    {"timed_out", r.counters.timedOut},
                    {"ids", r.counters.ids},
                    {"last_count", r.count.empty() ? json(nullptr) : json(r.count.back())},
                    {"absolute_counts", r.absolute.empty() ? json(nullptr) : json(r.absolute.back())},
                    {"turns", turns},
                    {"mean_rate_counts_per_s", r.rate}});
    char line[200];
    std::snprintf(line, sizeof line, "%4zu %9llu %11llu %11llu %11llu %11llu %10u %16.4f %10.0f\n", i + 1,
                  static_cast<unsigned long long>(r.counters.good), static_cast<unsigned long long>(r.counters.badChecksum),
                  static_cast<unsigned long long>(r.counters.badFrame), static_cast<unsigned long long>(r.counters.skippedBytes),
                  static_cast<unsigned long long>(r.counters.timedOut), r.count.empty() ? 0u : r.count.back(), turns, r.rate);
    t << line;
  }
  emit(out, {{"command", "encoder replay"}, {"file", a.file}, {"transfers", ts.size()}, {"axes", list}}, t.str());
}

struct LiveArgs {
  std::string devices, robot = "rv2f";
  double seconds = 1.0, periodUs = 250, timeoutUs = 200;
  int baud = 2500000;
};

/// Poll real encoders on serial ports for a while and report what came back.
void runLive(const Output& out, const LiveArgs& a) {
  encoder::MonitorSource src;
  src.kind = encoder::MonitorSource::Kind::Serial;
  std::stringstream ss(a.devices);
  for (std::string d; std::getline(ss, d, ',');)
    if (!d.empty()) src.devices.push_back(d);
  src.baud = a.baud;
  src.requestPeriod = a.periodUs * 1e-6;
  src.replyTimeout = a.timeoutUs * 1e-6;
  std::vector<encoder::AxisScale> scales;
  try {
    scales = encoder::scalesOf(model::loadRobot(a.robot));
  } catch (const model::ModelError& e) {
    throw UsageError(std::string("--robot: ") + e.what());
  }
  encoder::EncoderMonitor mon;
  std::string err;
  if (!mon.start(src, scales, err)) throw UsageError("--devices: " + err);
  std::this_thread::sleep_for(std::chrono::duration<double>(a.seconds));
  mon.stop();
  encoder::Snapshot s;
  mon.snapshots().read(s);
  json list = json::array();
  std::ostringstream t;
  t << "axis  device            id      frames  bad check  bad frame  timed out   IC         angle [deg]  rate [deg/s]\n";
  for (int i = 0; i < s.axes; ++i) {
    const auto& r = s.axis[static_cast<std::size_t>(i)];
    list.push_back(
        {{"axis", i + 1},
         {"device", src.devices[static_cast<std::size_t>(i)]},
         {"id", r.haveId ? json(r.id) : json(nullptr)},
         {"requests", r.requests},
         {"good", r.counters.good},
         {"bad_checksum", r.counters.badChecksum},
         {"bad_frame", r.counters.badFrame},
         {"timed_out", r.counters.timedOut},
         {"count", r.valid ? json(r.count) : json(nullptr)},
         {"absolute_counts", r.absolute},
         {"angle_rad", r.angle},
         {"rate_rad_s", r.rate},
         {"resolution_assumed", i < static_cast<int>(scales.size()) ? scales[static_cast<std::size_t>(i)].assumed : true}});
    char line[220];
    std::snprintf(line, sizeof line, "%4d  %-16s %6s %9llu %10llu %10llu %10llu %10u %12.4f %13.3f\n", i + 1,
                  src.devices[static_cast<std::size_t>(i)].c_str(), r.haveId ? std::to_string(r.id).c_str() : "-",
                  static_cast<unsigned long long>(r.counters.good), static_cast<unsigned long long>(r.counters.badChecksum),
                  static_cast<unsigned long long>(r.counters.badFrame), static_cast<unsigned long long>(r.counters.timedOut),
                  r.count, r.angle * 180 / M_PI, r.rate * 180 / M_PI);
    t << line;
  }
  if (s.error[0]) t << "stopped: " << s.error << "\n";
  emit(out,
       {{"command", "encoder live"},
        {"seconds", a.seconds},
        {"axes", list},
        {"error", s.error[0] ? json(s.error) : json(nullptr)}},
       t.str());
}

}  // namespace

void addEncoderCommands(CLI::App& app, const Output& out, std::function<void()>& action) {
  CLI::App* e = app.add_subcommand("encoder", "The RV-2F encoder bus: captures, their replay and decoding");
  e->require_subcommand(1);
  auto g = std::make_shared<GenerateArgs>();
  CLI::App* gen = e->add_subcommand("generate",
                                    "Write a realistic capture: each axis polled ~4 times per ms, encoders following a motion,\n"
                                    "with optional garbage, dropped and corrupted bytes and unanswered requests");
  gen->add_option("--out", g->out, "capture file (text: <time s> <axis> <'>'|'<'> <hex bytes>)")->required();
  gen->add_option("--axes", g->o.axes, "buses")->capture_default_str()->check(CLI::Range(1, 16));
  gen->add_option("--duration", g->o.duration, "[s]")->capture_default_str()->check(CLI::Range(0.001, 600.0));
  gen->add_option("--rate", g->o.requestRate, "requests per second and bus")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 20000.0));
  gen->add_option("--garbage", g->o.garbageRate, "share of replies after a burst of garbage")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  gen->add_option("--drop", g->o.dropRate, "share of replies losing a byte")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  gen->add_option("--corrupt", g->o.corruptRate, "share of replies with a byte changed")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  gen->add_option("--silence", g->o.silenceRate, "share of requests never answered")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  gen->add_option("--seed", g->o.seed, "random seed")->capture_default_str();
  gen->callback([&out, &action, g] { action = [&out, g] { runGenerate(out, *g); }; });

  auto r = std::make_shared<ReplayArgs>();
  CLI::App* rep = e->add_subcommand("replay",
                                    "Decode a capture: frames per axis, error counters, counts and turns across the wrap-around");
  rep->add_option("file", r->file, "capture file")->required();
  rep->add_option("--axes", r->axes, "buses to decode")->capture_default_str()->check(CLI::Range(1, 16));
  rep->add_option("--timeout-us", r->timeoutUs, "a reply later than this after its request is timed out [us]")
      ->capture_default_str()
      ->check(CLI::Range(10.0, 100000.0));
  rep->callback([&out, &action, r] { action = [&out, r] { runReplay(out, *r); }; });

  auto l = std::make_shared<LiveArgs>();
  CLI::App* live = e->add_subcommand(
      "live",
      "Poll encoders on serial ports (one RS-485 bus per axis, 2.5 Mbit/s 8N1) and report\n"
      "their IDs, frames, errors, counts and joint angles (through the robot file's encoder data)");
  live->add_option("--devices", l->devices, "serial devices in axis order, e.g. /dev/ttyUSB0,/dev/ttyUSB1")->required();
  live->add_option("--seconds", l->seconds, "how long to poll [s]")->capture_default_str()->check(CLI::Range(0.01, 3600.0));
  live->add_option("--baud", l->baud, "bit rate [bit/s]")->capture_default_str()->check(CLI::Range(1200, 12000000));
  live->add_option("--period-us", l->periodUs, "between requests on each bus [us]")
      ->capture_default_str()
      ->check(CLI::Range(50.0, 1e6));
  live->add_option("--timeout-us", l->timeoutUs, "reply timeout [us]")->capture_default_str()->check(CLI::Range(10.0, 1e6));
  live->add_option("--robot", l->robot, "robot whose encoder resolution and gear ratios turn counts into angles")
      ->capture_default_str();
  live->callback([&out, &action, l] { action = [&out, l] { runLive(out, *l); }; });
}

}  // namespace wb::cli
