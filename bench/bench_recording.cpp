// SPDX-License-Identifier: Apache-2.0
// Opening an hour's recording: one hour of the RV-2F at 3.5 ms (1 028 572 rows, tool pose
// columns included) written here by the recorder, then read back by loadRecording and
// summarised, median of 3, against two peers measured in the same run on the same file:
// reading its bytes (the floor: the page cache) and parsing it line by line with strtod
// (what a plain CSV reader does). Memory: resident growth while the recording is held.
// Wall time on this machine: informative, never asserted.
//   bench_recording [rows]     (default: one hour)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include "model/RobotLoader.hpp"
#include "record/CsvRecorder.hpp"
#include "record/Recording.hpp"
#include "record/RecordingSummary.hpp"
#include "record/ReplayIndex.hpp"
#include "util/ProcessStats.hpp"

using namespace wb;
using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void writeHour(const std::string& path, std::uint64_t rows) {
  const auto m = std::make_shared<const model::RobotModel>(model::loadRobot("rv2f"));
  record::CsvRecorder rec;
  std::string err;
  if (!rec.open(path, {"rv2f", "sim", "bench", 3.5e-3, 6, m}, err)) {
    std::fprintf(stderr, "bench_recording: %s\n", err.c_str());
    std::exit(2);
  }
  engine::CycleSample s;
  s.dof = 6;
  for (std::uint64_t c = 0; c < rows; ++c) {
    s.cycle = c;
    s.t = 3.5e-3 * static_cast<double>(c);
    for (std::size_t i = 0; i < 6; ++i) {
      s.qRef[i] = 0.4 * std::sin(0.7 * s.t + static_cast<double>(i));
      s.q[i] = s.qRef[i] - 2e-4 * std::cos(3.1 * s.t + static_cast<double>(i));
      s.qCmd[i] = s.qRef[i];
      s.qd[i] = 0.28 * std::cos(0.7 * s.t + static_cast<double>(i));
    }
    s.wakeLatencyNs = 30000 + static_cast<std::int64_t>(c * 7919 % 40000);
    s.computeNs = 6000 + static_cast<std::int64_t>(c * 104729 % 3000);
    rec.write(s);
    if (c % 4096 == 0) rec.flush();
  }
  rec.close("the benchmark's hour is written");
}

std::size_t readBytes(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  std::vector<char> buf(4u << 20);
  std::size_t total = 0;
  for (std::size_t got; (got = std::fread(buf.data(), 1, buf.size(), f.get())) > 0;) total += got;
  return total;
}

// A plain reader: getline-sized lines and strtod, into the same column layout.
std::size_t strtodRead(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  char* line = nullptr;
  std::size_t cap = 0;
  std::vector<std::vector<double>> cols;
  bool header = true;
  while (getline(&line, &cap, f.get()) > 0) {
    if (header) {
      cols.resize(static_cast<std::size_t>(std::count(line, line + std::strlen(line), ',') + 1));
      header = false;
      continue;
    }
    char* p = line;
    for (auto& c : cols) {
      c.push_back(std::strtod(p, &p));
      if (*p == ',') ++p;
    }
  }
  std::free(line);
  return cols.empty() ? 0 : cols.front().size();
}

}  // namespace

int main(int argc, char** argv) {
  const std::uint64_t rows = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : static_cast<std::uint64_t>(3600.0 / 3.5e-3);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("wb-bench-recording-" + std::to_string(::getpid()) + ".csv")).string();
  auto t0 = Clock::now();
  writeHour(path, rows);
  const double written = seconds(t0);
  const double mb = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  std::printf("recording: %llu rows (%.0f s at 3.5 ms), %.0f MB, written by the recorder in %.1f s\n",
              static_cast<unsigned long long>(rows), static_cast<double>(rows) * 3.5e-3, mb, written);
  std::vector<double> bytes, plain, ours, summary, draw;
  double heldMb = 0;
  std::size_t got = 0;
  for (int k = 0; k < 3; ++k) {
    t0 = Clock::now();
    (void)readBytes(path);
    bytes.push_back(seconds(t0));
    t0 = Clock::now();
    got = strtodRead(path);
    plain.push_back(seconds(t0));
    const auto before = util::residentBytes();
    t0 = Clock::now();
    const record::Recording r = record::loadRecording(path);
    ours.push_back(seconds(t0));
    heldMb = static_cast<double>(util::residentBytes() - std::min(before, util::residentBytes())) / 1e6;
    t0 = Clock::now();
    const record::RecordingSummary s = record::summarize(r);
    summary.push_back(seconds(t0));
    // What the Replay dock draws of the whole hour at 1000 pixel columns: joint 1 and its
    // reference, its tracking error, x y z and the two timing columns (8 series).
    t0 = Clock::now();
    std::vector<double> xt, xy;
    std::size_t points = 0;
    const auto& t = *r.column("t_s");
    const auto* q1 = r.column("q1_rad");
    const auto* r1 = r.column("q_ref1_rad");
    for (const char* name : {"q1_rad", "q_ref1_rad", "x_m", "y_m", "z_m", "wake_latency_us", "compute_us"}) {
      const auto* c = r.column(name);
      if (!c) {
        std::fprintf(stderr, "bench_recording: the recording has no %s column\n", name);
        return 1;
      }
      record::minMaxPerColumn(t, t.front(), t.back(), 1000, [c](std::size_t i) { return (*c)[i]; }, xt, xy);
      points += xt.size();
    }
    record::minMaxPerColumn(t, t.front(), t.back(), 1000, [q1, r1](std::size_t i) { return (*r1)[i] - (*q1)[i]; }, xt, xy);
    points += xt.size();
    draw.push_back(seconds(t0));
    if (points > 8 * 2000) {
      std::fprintf(stderr, "bench_recording: %zu points drawn for 8 series at 1000 columns\n", points);
      return 1;
    }
    if (r.rows() != rows || got != rows || s.samplesDropped != 0) {
      std::fprintf(stderr, "bench_recording: read %zu / %zu rows of %llu, %llu dropped\n", r.rows(), got,
                   static_cast<unsigned long long>(rows), static_cast<unsigned long long>(s.samplesDropped));
      std::filesystem::remove(path);
      std::filesystem::remove(path + ".json");
      return 1;
    }
  }
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".json");
  const double o = median(ours), b = median(bytes), p = median(plain);
  std::printf("peer: reading its bytes %.2f s; a getline + strtod reader %.2f s (medians of 3)\n", b, p);
  std::printf("loadRecording: %.2f s (%.2fx the byte read, %.2fx the strtod reader), summary %.2f s; open to summary %.2f s\n", o,
              o / b, o / p, median(summary), o + median(summary));
  std::printf("the Replay dock's plots of the whole recording (8 series, 2 points per column of 1000): %.3f s, %.3fx the read\n",
              median(draw), median(draw) / o);
  std::printf("memory held by the loaded recording: %.0f MB (%.2f of the file's size; 8 bytes per number)\n", heldMb, heldMb / mb);
  return 0;
}
