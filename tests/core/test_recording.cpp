// SPDX-License-Identifier: Apache-2.0
// Recordings read back: what the recorder wrote comes back value for value, the summary's
// figures match ones computed here from the samples themselves, malformed rows are named by
// line and column and the rest loads, and a cut is a recording of its own.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <unistd.h>

#include "model/RobotLoader.hpp"
#include "record/CsvRecorder.hpp"
#include "record/Recording.hpp"
#include "record/RecordingCut.hpp"
#include "record/RecordingSummary.hpp"
#include "record/ReplayIndex.hpp"

using namespace wb;

namespace {

std::string tempPath(const std::string& name) { return testing::TempDir() + "wb_recording_" + std::to_string(getpid()) + "_" + name; }

std::string readText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}

// 2 000 cycles of a 6-axis arm with a known tracking error, wake latency and compute time;
// cycles 700..702 are never handed to the recorder (as the ring would drop them) and the
// last cycle carries a stop code.
struct Synthetic {
  static constexpr int kDof = 6;
  static constexpr double kPeriod = 3.5e-3;
  std::vector<engine::CycleSample> samples;

  Synthetic() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (std::uint64_t c = 100; c < 2100; ++c) {
      if (c >= 700 && c <= 702) continue;
      engine::CycleSample s;
      s.cycle = c;
      s.t = 1.25 + static_cast<double>(c) * kPeriod;
      s.dof = kDof;
      for (int i = 0; i < kDof; ++i) {
        const auto k = static_cast<std::size_t>(i);
        s.qRef[k] = 0.3 * std::sin(0.5 * s.t + i);
        s.q[k] = s.qRef[k] + 1e-3 * (i + 1) * u(rng);
        s.qCmd[k] = s.qRef[k];
        s.qd[k] = 0.15 * std::cos(0.5 * s.t + i);
      }
      s.wakeLatencyNs = 20000 + static_cast<std::int64_t>(15000 * (1 + u(rng)));
      s.computeNs = 5000 + static_cast<std::int64_t>(2000 * (1 + u(rng)));
      s.stop = c == 2099 ? engine::StopReason::FollowingError : engine::StopReason::None;
      samples.push_back(s);
    }
  }

  void write(const std::string& path) const {
    const auto m = std::make_shared<const model::RobotModel>(model::loadRobot("rv2f"));
    record::CsvRecorder rec;
    std::string err;
    ASSERT_TRUE(rec.open(path, {"rv2f", "sim", "test", kPeriod, kDof, m}, err)) << err;
    for (const auto& s : samples) rec.write(s);
    rec.close("the test ended it");
  }
};

// The nearest-rank quantile, written out here rather than taken from the library.
double rank(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::max<std::size_t>(k, 1) - 1];
}

}  // namespace

TEST(Recording, ReadsBackWhatTheRecorderWrote) {
  const Synthetic syn;
  const std::string path = tempPath("back.csv");
  syn.write(path);
  const record::Recording r = record::loadRecording(path);
  ASSERT_EQ(r.rows(), syn.samples.size());
  EXPECT_EQ(r.badRows, 0u);
  EXPECT_TRUE(r.notes.empty()) << r.notes.front();
  EXPECT_TRUE(r.info.hasSidecar);
  EXPECT_TRUE(r.info.finished);
  EXPECT_EQ(r.info.robot, "rv2f");
  EXPECT_EQ(r.info.link, "sim");
  EXPECT_EQ(r.info.dof, 6);
  EXPECT_DOUBLE_EQ(r.info.period, Synthetic::kPeriod);
  EXPECT_EQ(r.names, [] {
    std::vector<std::string> v;
    std::stringstream h(record::CsvRecorder::header(6, true));
    for (std::string c; std::getline(h, c, ',');) v.push_back(c);
    return v;
  }());
  // Value for value: the recorder writes the shortest text that reads back the same double.
  const auto* q3 = r.column("q3_rad");
  const auto* cyc = r.column("cycle");
  const auto* eng = r.column("engine_t_s");
  ASSERT_TRUE(q3 && cyc && eng);
  for (std::size_t k = 0; k < syn.samples.size(); ++k) {
    ASSERT_EQ((*q3)[k], syn.samples[k].q[2]) << k;
    ASSERT_EQ((*cyc)[k], static_cast<double>(syn.samples[k].cycle)) << k;
    ASSERT_EQ((*eng)[k], syn.samples[k].t) << k;
  }
  EXPECT_EQ(r.column("t_s")->front(), 0.0);
  EXPECT_EQ(r.column("no_such_column"), nullptr);
}

TEST(Recording, TheSummaryMatchesTheSamples) {
  const Synthetic syn;
  const std::string path = tempPath("summary.csv");
  syn.write(path);
  const record::RecordingSummary s = record::summarize(record::loadRecording(path));
  EXPECT_EQ(s.robot, "rv2f");
  EXPECT_EQ(s.link, "sim");
  EXPECT_TRUE(s.finished);
  EXPECT_EQ(s.samples, 1997u);
  EXPECT_EQ(s.cycles, 2000u);
  EXPECT_EQ(s.samplesDropped, 3u);
  EXPECT_NEAR(s.duration, syn.samples.back().t - syn.samples.front().t, 1e-12);
  EXPECT_EQ(s.stopReason, engine::stopReasonName(engine::StopReason::FollowingError));
  ASSERT_EQ(s.maxTrackingError.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    double mx = 0, sq = 0;
    for (const auto& c : syn.samples) {
      const double e = c.qRef[static_cast<std::size_t>(i)] - c.q[static_cast<std::size_t>(i)];
      mx = std::max(mx, std::abs(e));
      sq += e * e;
    }
    EXPECT_NEAR(s.maxTrackingError[static_cast<std::size_t>(i)], mx, 1e-15) << i;
    EXPECT_NEAR(s.rmsTrackingError[static_cast<std::size_t>(i)], std::sqrt(sq / 1997.0), 1e-15) << i;
    EXPECT_GT(mx, 0.5e-3 * (i + 1)) << "the error the samples carry";
  }
  std::vector<double> wake, comp;
  for (const auto& c : syn.samples) {
    wake.push_back(static_cast<double>(c.wakeLatencyNs) * 1e-9);
    comp.push_back(static_cast<double>(c.computeNs) * 1e-9);
  }
  EXPECT_EQ(s.wakeLatency.count, 1997u);
  EXPECT_NEAR(s.wakeLatency.p50, rank(wake, 0.5), 1e-12);
  EXPECT_NEAR(s.wakeLatency.p99, rank(wake, 0.99), 1e-12);
  EXPECT_NEAR(s.wakeLatency.max, *std::max_element(wake.begin(), wake.end()), 1e-12);
  EXPECT_NEAR(s.compute.p999, rank(comp, 0.999), 1e-12);
  EXPECT_NEAR(s.compute.min, *std::min_element(comp.begin(), comp.end()), 1e-12);
}

TEST(Recording, MalformedRowsAreNamedAndTheRestLoads) {
  const std::string path = tempPath("bad.csv");
  writeText(path,
            "t_s,q1_rad,q_ref1_rad,cycle\n"
            "0,0.1,0.1,1\n"
            "0.001,0.2,zero,2\n"      // line 3: column 3 is not a number
            "0.002,0.3,0.3\n"         // line 4: a field short
            "\n"                      // a blank line carries nothing
            "0.003,0.4,0.4,4,9\n"     // line 6: a field too many
            "0.004,nan,0.5,5\n"       // line 7: column 2 is not finite
            "0.005,,0.6,6\n"          // line 8: column 2 is empty
            "0.006,0.7,0.7,7\n"
            "0.007,0.8,0.8,8\n"
            "0.008,0.9,0.9,9");       // line 11: whole, though the file ends without a newline
  const record::Recording r = record::loadRecording(path);
  EXPECT_EQ(r.rows(), 4u);
  EXPECT_EQ(r.badRows, 5u);
  ASSERT_EQ(r.problems.size(), 5u);
  EXPECT_EQ(r.describe(r.problems[0]), path + ": line 3, column 3 (q_ref1_rad): 'zero' is not a number");
  EXPECT_EQ(r.describe(r.problems[1]), path + ": line 4: 3 fields, the header has 4");
  EXPECT_EQ(r.describe(r.problems[2]), path + ": line 6: more than the header's 4 fields");
  EXPECT_EQ(r.describe(r.problems[3]), path + ": line 7, column 2 (q1_rad): 'nan' is not a finite number");
  EXPECT_EQ(r.describe(r.problems[4]), path + ": line 8, column 2 (q1_rad): an empty field");
  EXPECT_EQ(r.problems[4].line, 8u);
  EXPECT_FALSE(r.info.hasSidecar);
  EXPECT_EQ(r.info.dof, 1) << "from the q<i>_rad columns";
  EXPECT_NEAR(r.info.period, 0.001, 1e-12) << "the median step of t_s";
  const auto* t = r.column("t_s");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(*t, (std::vector<double>{0, 0.006, 0.007, 0.008}));
  EXPECT_EQ(*r.column("cycle"), (std::vector<double>{1, 7, 8, 9}));
  // The five left out lie between rows read: cycles the file holds, not drops.
  EXPECT_EQ(r.badRowsBetween, 5u);
  EXPECT_EQ(record::summarize(r).samplesDropped, 0u);
  // A last line cut short is named like any other, and said to be cut short.
  const std::string cutShort = tempPath("cut_short.csv");
  writeText(cutShort, "t_s,q1_rad\n0,0.1\n0.001,0.2\n0.002");
  const record::Recording c = record::loadRecording(cutShort);
  EXPECT_EQ(c.rows(), 2u);
  ASSERT_EQ(c.problems.size(), 1u);
  EXPECT_EQ(c.describe(c.problems[0]), cutShort + ": line 4: 1 field, the header has 2");
  EXPECT_NE(std::find(c.notes.begin(), c.notes.end(), "the last line is incomplete (the recording was cut short?)"), c.notes.end());
  EXPECT_EQ(c.badRowsBetween, 0u) << "after the last row read";
}

TEST(Recording, RefusalsNameTheFileAndTheReason) {
  auto refusal = [](const std::string& path) {
    try {
      (void)record::loadRecording(path);
    } catch (const record::RecordingError& e) {
      return std::string(e.what());
    }
    return std::string("(loaded)");
  };
  const std::string missing = tempPath("missing.csv");
  EXPECT_EQ(refusal(missing).rfind(missing + ": cannot open the recording", 0), 0u) << refusal(missing);
  const std::string empty = tempPath("empty.csv");
  writeText(empty, "");
  EXPECT_EQ(refusal(empty), empty + ": an empty file: not a recording");
  const std::string twice = tempPath("twice.csv");
  writeText(twice, "t_s,q1_rad,t_s\n0,0,0\n");
  EXPECT_EQ(refusal(twice), twice + ": line 1, column 3: the column 't_s' appears twice");
  const std::string unnamed = tempPath("unnamed.csv");
  writeText(unnamed, "t_s,,q1_rad\n");
  EXPECT_EQ(refusal(unnamed), unnamed + ": line 1, column 2: a column without a name");
  // A newer sidecar is refused by name; a broken one costs only the description.
  const std::string newer = tempPath("newer.csv");
  writeText(newer, "t_s,q1_rad\n0,0\n");
  writeText(newer + ".json", R"({"format": "wb-recording/9", "robot": "rv2f"})");
  EXPECT_EQ(refusal(newer), newer + ".json: /format: \"wb-recording/9\" is a format this workbench does not read (it reads " +
                                std::string(record::kRecordingFormat) + ")");
  const std::string broken = tempPath("broken.csv");
  writeText(broken, "t_s,q1_rad\n0,0\n0.5,1\n");
  writeText(broken + ".json", R"({"format": "wb-recording/2", "period_s": "fast"})");
  const record::Recording b = record::loadRecording(broken);
  EXPECT_EQ(b.rows(), 2u);
  EXPECT_FALSE(b.info.hasSidecar);
  ASSERT_EQ(b.notes.size(), 1u);
  EXPECT_EQ(b.notes[0], "sidecar not used: " + broken + ".json: /period_s: expected a number, got string");
  EXPECT_DOUBLE_EQ(b.info.period, 0.5);
  const std::string foreign = tempPath("foreign.csv");
  writeText(foreign, "t_s,q1_rad\n0,0\n");
  writeText(foreign + ".json", R"({"format": "something/1"})");
  const record::Recording f = record::loadRecording(foreign);
  EXPECT_EQ(f.rows(), 1u);
  EXPECT_FALSE(f.info.hasSidecar);
  ASSERT_EQ(f.notes.size(), 1u);
  EXPECT_NE(f.notes[0].find("is not a recording's sidecar"), std::string::npos) << f.notes[0];
}

TEST(Recording, ACutIsARecordingOfItsOwn) {
  const Synthetic syn;
  const std::string path = tempPath("whole.csv");
  syn.write(path);
  const record::Recording whole = record::loadRecording(path);
  const std::string part = tempPath("part.csv");
  const record::CutResult c = record::cutRecording(path, 2.0, 3.0, part);
  const record::Recording r = record::loadRecording(part);
  // The rows kept are exactly those of the window, t_s counted from the first.
  std::vector<std::size_t> kept;
  for (std::size_t k = 0; k < whole.rows(); ++k)
    if (whole.columns[0][k] >= 2.0 && whole.columns[0][k] <= 3.0) kept.push_back(k);
  ASSERT_EQ(r.rows(), kept.size());
  EXPECT_EQ(c.rows, kept.size());
  EXPECT_EQ(r.names, whole.names);
  EXPECT_EQ(r.badRows, 0u);
  const double t0 = whole.columns[0][kept.front()];
  for (std::size_t i = 0; i < kept.size(); ++i) {
    ASSERT_EQ(r.columns[0][i], whole.columns[0][kept[i]] - t0);
    for (std::size_t col = 1; col < whole.names.size(); ++col) ASSERT_EQ(r.columns[col][i], whole.columns[col][kept[i]]);
  }
  EXPECT_NEAR(c.duration, whole.columns[0][kept.back()] - t0, 1e-12);
  // Its sidecar describes the part and says where it came from; the gap of three cycles
  // (at 700..702, t_s 2.1 s) lies in the window.
  EXPECT_TRUE(r.info.hasSidecar);
  EXPECT_TRUE(r.info.finished);
  EXPECT_EQ(r.info.robot, "rv2f");
  EXPECT_TRUE(r.notes.empty()) << r.notes.front();
  const auto side = nlohmann::json::parse(readText(part + ".json"));
  EXPECT_EQ(side["samples"], kept.size());
  EXPECT_EQ(side["cycles"], kept.size() + 3);
  EXPECT_EQ(side["samples_dropped"], 3);
  EXPECT_EQ(side["cut"]["source"], path);
  EXPECT_EQ(side["stop_reason"], "none");
  const record::RecordingSummary s = record::summarize(r);
  EXPECT_EQ(s.samplesDropped, 3u);
}

TEST(Recording, ACutThatCannotBeMadeWritesNothing) {
  const Synthetic syn;
  const std::string path = tempPath("src.csv");
  syn.write(path);
  const std::string before = readText(path);
  const std::string out = tempPath("nothing.csv");
  std::remove(out.c_str());
  auto refusal = [&](double from, double to, const std::string& o) {
    try {
      (void)record::cutRecording(path, from, to, o);
    } catch (const record::RecordingError& e) {
      return std::string(e.what());
    }
    return std::string("(cut)");
  };
  EXPECT_NE(refusal(50, 60, out).find("no row between 50.000000 s and 60.000000 s"), std::string::npos) << refusal(50, 60, out);
  EXPECT_NE(refusal(3, 2, out).find("must run forwards"), std::string::npos);
  EXPECT_NE(refusal(0, 1, path).find("is the recording being cut"), std::string::npos);
  EXPECT_NE(refusal(0, 1, path + ".json").find("is the recording being cut (or its sidecar)"), std::string::npos);
  EXPECT_EQ(readText(path + ".json").substr(0, 1), "{") << "the source's sidecar untouched";
  EXPECT_FALSE(std::ifstream(out).good());
  EXPECT_FALSE(std::ifstream(out + ".json").good());
  EXPECT_EQ(readText(path), before);
}

TEST(Replay, TheRowAtATimeIsTheLastOneAtOrBeforeIt) {
  const std::vector<double> t{0.0, 0.5, 1.0, 1.5};
  EXPECT_EQ(record::rowAt(t, -1.0), 0u);
  EXPECT_EQ(record::rowAt(t, 0.0), 0u);
  EXPECT_EQ(record::rowAt(t, 0.49), 0u);
  EXPECT_EQ(record::rowAt(t, 0.5), 1u);
  EXPECT_EQ(record::rowAt(t, 1.2), 2u);
  EXPECT_EQ(record::rowAt(t, 9.0), 3u);
  EXPECT_EQ(record::rowAt({}, 1.0), 0u);
}

TEST(Replay, AMillionRowsDrawAsTwoPointsPerColumnAndKeepEverySpike) {
  const std::size_t n = 1000000;
  std::vector<double> t(n), y(n);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 1e-3);
  for (std::size_t i = 0; i < n; ++i) t[i] = 3.5e-3 * static_cast<double>(i), y[i] = std::sin(t[i]) + noise(rng);
  const std::size_t spikeUp = 123457, spikeDown = 876543;  // one cycle each: must survive
  y[spikeUp] = 5.0;
  y[spikeDown] = -5.0;
  std::vector<double> dt, dy;
  const int columns = 800;
  record::minMaxPerColumn(t, t.front(), t.back(), columns, [&](std::size_t i) { return y[i]; }, dt, dy);
  ASSERT_EQ(dt.size(), dy.size());
  EXPECT_LE(dt.size(), 2u * columns);
  EXPECT_GE(dt.size(), 2u * (columns - 1));
  EXPECT_EQ(*std::max_element(dy.begin(), dy.end()), 5.0);
  EXPECT_EQ(*std::min_element(dy.begin(), dy.end()), -5.0);
  EXPECT_TRUE(std::is_sorted(dt.begin(), dt.end()));
  // Each column's pair is the brute-force min and max of the rows in it.
  const double span = (t.back() - t.front()) / columns;
  for (int c : {0, 17, 400, columns - 1}) {
    double lo = 1e300, hi = -1e300;
    for (std::size_t i = 0; i < n; ++i) {
      const int col = std::min(columns - 1, static_cast<int>((t[i] - t.front()) / span));
      if (col == c) lo = std::min(lo, y[i]), hi = std::max(hi, y[i]);
    }
    bool found = false;
    for (std::size_t k = 0; k + 1 < dy.size(); k += 2)
      if (std::min(dy[k], dy[k + 1]) == lo && std::max(dy[k], dy[k + 1]) == hi) found = true;
    EXPECT_TRUE(found) << "column " << c;
  }
  // A window inside: only its rows; a short one: every row as it is.
  record::minMaxPerColumn(t, 100.0, 100.0 + 10 * 3.5e-3, columns, [&](std::size_t i) { return y[i]; }, dt, dy);
  const auto inWindow = std::count_if(t.begin(), t.end(), [](double v) { return v >= 100.0 && v <= 100.0 + 10 * 3.5e-3; });
  ASSERT_GE(inWindow, 10);
  ASSERT_EQ(dt.size(), static_cast<std::size_t>(inWindow));
  for (std::size_t k = 0; k < dt.size(); ++k) {
    EXPECT_GE(dt[k], 100.0);
    EXPECT_LE(dt[k], 100.0 + 10 * 3.5e-3 + 1e-12);
    EXPECT_EQ(dy[k], y[record::rowAt(t, dt[k])]);
  }
  record::minMaxPerColumn(t, 5.0, 4.0, columns, [&](std::size_t i) { return y[i]; }, dt, dy);  // backwards: nothing
  EXPECT_TRUE(dt.empty());
}

TEST(Replay, StopsAreEventsWithTheSidecarsNames) {
  const std::string csv = tempPath("stops.csv");
  Synthetic().write(csv);
  const record::Recording r = record::loadRecording(csv);
  const auto events = record::stopEvents(r);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_DOUBLE_EQ(events[0].t, r.column("t_s")->back());
  EXPECT_EQ(events[0].name, "following_error");  // as the sidecar names the code
  std::remove(csv.c_str());
  std::remove((csv + ".json").c_str());
}
