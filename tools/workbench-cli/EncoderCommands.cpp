#include "EncoderCommands.hpp"

#include <fstream>
#include <iomanip>
#include <sstream>

#include "encoder/Capture.hpp"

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
  t << g.transfers.size() << " transfers (" << requests << " requests) on " << a.o.axes << " buses over " << a.o.duration << " s written to "
    << a.out << "\n";
  emit(out, {{"command", "encoder generate"}, {"file", a.out}, {"transfers", g.transfers.size()}, {"requests", requests}, {"axes", a.o.axes}},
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
    list.push_back({{"axis", i + 1}, {"good", r.counters.good}, {"bad_checksum", r.counters.badChecksum}, {"bad_frame", r.counters.badFrame},
                    {"skipped_bytes", r.counters.skippedBytes}, {"timed_out", r.counters.timedOut}, {"ids", r.counters.ids},
                    {"last_count", r.count.empty() ? json(nullptr) : json(r.count.back())},
                    {"absolute_counts", r.absolute.empty() ? json(nullptr) : json(r.absolute.back())}, {"turns", turns},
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

}  // namespace

void addEncoderCommands(CLI::App& app, const Output& out, std::function<void()>& action) {
  CLI::App* e = app.add_subcommand("encoder", "The RV-2F encoder bus: captures, their replay and decoding");
  e->require_subcommand(1);
  auto g = std::make_shared<GenerateArgs>();
  CLI::App* gen = e->add_subcommand("generate", "Write a realistic capture: each axis polled ~4 times per ms, encoders following a motion,\n"
                                                "with optional garbage, dropped and corrupted bytes and unanswered requests");
  gen->add_option("--out", g->out, "capture file (text: <time s> <axis> <'>'|'<'> <hex bytes>)")->required();
  gen->add_option("--axes", g->o.axes, "buses")->capture_default_str()->check(CLI::Range(1, 16));
  gen->add_option("--duration", g->o.duration, "[s]")->capture_default_str()->check(CLI::Range(0.001, 600.0));
  gen->add_option("--rate", g->o.requestRate, "requests per second and bus")->capture_default_str()->check(CLI::Range(1.0, 20000.0));
  gen->add_option("--garbage", g->o.garbageRate, "share of replies after a burst of garbage")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  gen->add_option("--drop", g->o.dropRate, "share of replies losing a byte")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  gen->add_option("--corrupt", g->o.corruptRate, "share of replies with a byte changed")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  gen->add_option("--silence", g->o.silenceRate, "share of requests never answered")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  gen->add_option("--seed", g->o.seed, "random seed")->capture_default_str();
  gen->callback([&out, &action, g] { action = [&out, g] { runGenerate(out, *g); }; });

  auto r = std::make_shared<ReplayArgs>();
  CLI::App* rep = e->add_subcommand("replay", "Decode a capture: frames per axis, error counters, counts and turns across the wrap-around");
  rep->add_option("file", r->file, "capture file")->required();
  rep->add_option("--axes", r->axes, "buses to decode")->capture_default_str()->check(CLI::Range(1, 16));
  rep->add_option("--timeout-us", r->timeoutUs, "a reply later than this after its request is timed out [us]")
      ->capture_default_str()
      ->check(CLI::Range(10.0, 100000.0));
  rep->callback([&out, &action, r] { action = [&out, r] { runReplay(out, *r); }; });
}

}  // namespace wb::cli
