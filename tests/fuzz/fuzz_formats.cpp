// SPDX-License-Identifier: Apache-2.0
// Fuzz target of every file format the workbench reads: valid files, mutated N times with a
// fixed seed (byte flips, truncation, huge numbers, NaN/Inf, wrong types, deep nesting,
// missing and duplicated keys, 10 MB strings, bytes that are not UTF-8), each written to a
// file and handed to the loader the CLI and the GUI use. A case fails when the loader
// crashes (the sanitizer builds run this too), takes longer than a hang bound, lets
// anything but a std::exception escape, or refuses with a message that does not name the
// file, has no reason, or is not printable (invalid UTF-8 or control characters, which
// JSON output and the GUI cannot carry). A failing input is kept as fuzz-failure-<format>.bin.
//   fuzz_formats <format|all> [cases] [seed]
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "encoder/Capture.hpp"
#include "ident/Dataset.hpp"
#include "ident/PolyModel.hpp"
#include "ident/Workflow.hpp"
#include "link/IoNames.hpp"
#include "model/RobotLoader.hpp"
#include "model/ToolSpec.hpp"
#include "model/Urdf.hpp"
#include "program/Planner.hpp"
#include "program/ProgramFile.hpp"
#include "session/SessionFile.hpp"
#include "record/CsvRecorder.hpp"
#include "record/Recording.hpp"
#include "record/RecordingCut.hpp"
#include "record/RecordingSummary.hpp"
#include "model/Urdf.hpp"
#include "trajectory/JointMove.hpp"
#include "trajectory/Preset.hpp"
#include "util/Printable.hpp"
#include "vision/CameraFile.hpp"
#include "vision/SceneFile.hpp"

namespace fs = std::filesystem;
using namespace wb;

namespace {

constexpr double kHangSeconds = 20.0;  // a bound for hangs only, far above any honest case

std::string readText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

struct ProblemUnnamed {};

struct Format {
  std::string name, extension;
  std::vector<std::string> seeds;
  std::function<void(const std::string& path)> load;
};

// ---- mutations
using Rng = std::mt19937_64;
std::size_t pick(Rng& r, std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(r() % n); }

const std::string& tenMegabytes() {
  static const std::string s(10u << 20, 'x');
  return s;
}

std::size_t lineStart(const std::string& s, std::size_t at) {
  const std::size_t p = s.rfind('\n', at == 0 ? 0 : at - 1);
  return p == std::string::npos ? 0 : p + 1;
}
std::size_t lineEnd(const std::string& s, std::size_t at) {
  const std::size_t p = s.find('\n', at);
  return p == std::string::npos ? s.size() : p + 1;
}

// Positions of numbers (a digit run with its sign, point and exponent).
void numberSpan(const std::string& s, std::size_t at, std::size_t& b, std::size_t& e) {
  auto inNumber = [&](char c) { return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' || c == '-' || c == '+'; };
  b = at;
  while (b > 0 && inNumber(s[b - 1])) --b;
  e = at;
  while (e < s.size() && inNumber(s[e])) ++e;
}

void mutateOnce(std::string& s, Rng& r) {
  static const char* const kNumbers[] = {"1e308", "1e999", "-1e999", "nan", "NaN", "inf", "-Infinity", "0", "-0", "1e-320",
                                         "99999999999999999999", "-1", "4294967296", "2147483648", "-2147483649", "1e30",
                                         "0x10", ".", "-", "1e", "3.5e-3"};
  static const char* const kValues[] = {"\"x\"", "[]", "{}", "null", "true", "[[1]]", "-1", "\"\"", "[1,2,3,4,5,6,7,8,9]",
                                        "{\"a\":1}", "\"nan\"", "1e999"};
  static const std::string kBytes[] = {"\xff\xfe", "\xc3\x28", "\xed\xa0\x80", std::string("\0", 1), "\x1b[31m", "\x80",
                                       "\xf4\x90\x80\x80", "\r", "\t", "\xe2\x82"};
  const std::size_t n = s.size();
  switch (pick(r, 12)) {
    case 0:  // byte flips
      for (int k = 1 + static_cast<int>(pick(r, 8)); k > 0 && n > 0; --k)
        s[pick(r, n)] ^= static_cast<char>(1u << pick(r, 8));
      break;
    case 1:  // truncation
      s.resize(pick(r, n + 1));
      break;
    case 2: {  // a number replaced by an extreme one
      std::size_t at = pick(r, n);
      while (at < n && !std::isdigit(static_cast<unsigned char>(s[at]))) ++at;
      if (at >= n) break;
      std::size_t b = 0, e = 0;
      numberSpan(s, at, b, e);
      s.replace(b, e - b, kNumbers[pick(r, std::size(kNumbers))]);
      break;
    }
    case 3: {  // a value of the wrong type (after a ':' in JSON and YAML)
      const std::size_t at = s.find(':', pick(r, n));
      if (at == std::string::npos) break;
      std::size_t e = at + 1;
      int depth = 0;
      while (e < s.size() && !(depth == 0 && (s[e] == ',' || s[e] == '}' || s[e] == '\n'))) {
        if (s[e] == '[' || s[e] == '{') ++depth;
        if (s[e] == ']' || s[e] == '}') --depth;
        if (depth < 0) break;
        ++e;
      }
      s.replace(at + 1, e - at - 1, kValues[pick(r, std::size(kValues))]);
      break;
    }
    case 4: {  // deep nesting
      // Mostly moderate depths; 10^5 levels (past any recursive parser's stack) now and then,
      // since building that many nested values is what makes a case slow.
      static const std::size_t kDepth[] = {64, 200, 1000, 3000, 10000};
      const std::size_t d = pick(r, 32) == 0 ? 100000 : kDepth[pick(r, std::size(kDepth))];
      const bool closed = r() % 2 == 0;
      const char open = r() % 2 ? '[' : '{';
      std::string nest(d, open);
      if (open == '{') {
        nest.clear();
        for (std::size_t k = 0; k < d; ++k) nest += "{\"a\":";
      }
      if (closed) nest += std::string(d, open == '[' ? ']' : '}');
      s.insert(pick(r, n + 1), nest);
      break;
    }
    case 5: {  // a line (a key) removed
      if (n == 0) break;
      const std::size_t at = pick(r, n);
      const std::size_t b = lineStart(s, at), e = lineEnd(s, at);
      s.erase(b, e - b);
      break;
    }
    case 6: {  // a line (a key) duplicated
      if (n == 0) break;
      const std::size_t at = pick(r, n);
      const std::size_t b = lineStart(s, at), e = lineEnd(s, at);
      s.insert(e, s.substr(b, e - b));
      break;
    }
    case 7: {  // a 10 MB string (rare: it is expensive) or a long one
      const std::size_t at = s.find('"', pick(r, n));
      const std::size_t where = at == std::string::npos ? pick(r, n + 1) : at + 1;
      if (pick(r, 128) == 0) s.insert(where, tenMegabytes());
      else s.insert(where, std::string(1 + pick(r, pick(r, 8) == 0 ? 70000 : 2000), static_cast<char>('a' + pick(r, 26))));
      break;
    }
    case 8: {  // bytes that are not UTF-8, controls
      s.insert(pick(r, n + 1), kBytes[pick(r, std::size(kBytes))]);
      break;
    }
    case 9: {  // a random chunk copied elsewhere
      if (n == 0) break;
      const std::size_t b = pick(r, n), len = 1 + pick(r, std::min<std::size_t>(64, n - b));
      s.insert(pick(r, n + 1), s.substr(b, len));
      break;
    }
    case 10: {  // two lines swapped
      if (n == 0) break;
      const std::size_t a = pick(r, n), b = pick(r, n);
      std::size_t a0 = lineStart(s, std::min(a, b)), a1 = lineEnd(s, std::min(a, b));
      std::size_t b0 = lineStart(s, std::max(a, b)), b1 = lineEnd(s, std::max(a, b));
      if (b0 < a1) break;
      const std::string la = s.substr(a0, a1 - a0), lb = s.substr(b0, b1 - b0);
      s.replace(b0, b1 - b0, la);
      s.replace(a0, a1 - a0, lb);
      break;
    }
    default:  // an empty file, or random bytes
      if (r() % 2) s.clear();
      else {
        s.resize(pick(r, 512));
        for (char& c : s) c = static_cast<char>(r());
      }
      break;
  }
}

// ---- seeds
std::vector<std::string> resourceFiles(const std::string& folder, const std::string& ext) {
  std::vector<std::string> out;
  std::vector<fs::path> paths;
  for (const auto& e : fs::directory_iterator(fs::path(WB_RESOURCE_DIR) / folder))
    if (e.path().extension() == ext) paths.push_back(e.path());
  std::sort(paths.begin(), paths.end());  // the seed order, and so the cases, are fixed
  for (const auto& p : paths) out.push_back(readText(p));
  return out;
}

std::vector<Format> formats(const fs::path& dir) {
  static const model::RobotModel rv2f = model::loadRobot("rv2f");
  std::vector<Format> f;
  f.push_back({"robot", ".json", resourceFiles("robots", ".json"), [](const std::string& p) { (void)model::loadRobotFile(p); }});
  {
    std::vector<std::string> urdf;
    for (const char* name : {"rv2f", "stanford", "puma560", "irp6", "twolink"}) urdf.push_back(model::exportUrdf(model::loadRobot(name)));
    urdf.push_back(readText(fs::path(WB_TEST_DATA_DIR) / "handarm_description" / "urdf" / "handarm.urdf"));  // a tree
    f.push_back({"urdf", ".urdf", urdf, [](const std::string& p) { (void)model::importUrdfFile(p); }});
  }
  {
    model::ToolSpec t;
    t.tcp.p = {0, 0.01, 0.12};
    t.payload.mass = 0.8;
    t.payload.com = {0, 0, 0.04};
    t.payload.inertia = Eigen::Vector3d(0.002, 0.002, 0.001).asDiagonal();
    f.push_back({"tool", ".tool.json", {model::toolToJson(t).dump(2)}, [](const std::string& p) { (void)model::loadToolFile(p); }});
  }
  f.push_back({"camera-yaml", ".yaml", resourceFiles("cameras", ".yaml"), [](const std::string& p) { (void)vision::loadCamera(p); }});
  {
    const fs::path json = dir / "seed-camera.json";
    vision::saveCamera(vision::defaultRig()[0], json.string());
    f.push_back({"camera-json", ".json", {readText(json)}, [](const std::string& p) { (void)vision::loadCamera(p); }});
  }
  f.push_back({"preset", ".json", resourceFiles("presets", ".json"), [](const std::string& p) { (void)trajectory::loadPreset(p, "rv2f"); }});
  f.push_back({"joint-path", ".json",
               {R"({
  "format": "wb-joint-path/1",
  "angle_unit": "deg",
  "method": "ptp5",
  "points": [
    {"t": 0, "q": [0, 10, 80, 0, 40, 0]},
    {"t": 1.5, "q": [30, 20, 70, 10, 30, -20]},
    {"t": 3, "q": [-20, 0, 90, 0, 45, 30]}
  ]
})",
                R"({"format": "wb-joint-path/1", "angle_unit": "rad", "method": "spline3",
 "points": [{"t": 0, "q": [0, 0.2, 1.4, 0, 0.7, 0]}, {"t": 0.5, "q": [0.1, 0.2, 1.4, 0, 0.7, 0]},
            {"t": 1.0, "q": [0.2, 0.3, 1.3, 0.1, 0.6, 0.1]}]})"},
               [](const std::string& p) { (void)trajectory::loadJointPath(p, rv2f); }});
  {
    std::ostringstream csv;
    csv << "t,u,y,note\n";
    for (int i = 0; i < 120; ++i) csv << i * 3.5e-3 << "," << (i / 10 % 2 ? 0.5 : -0.5) << "," << 0.01 * i << ",x\n";
    f.push_back({"ident-csv", ".csv", {csv.str()}, [](const std::string& p) { (void)ident::loadCsv(p, "t", "u", "y"); }});
  }
  {
    encoder::GeneratorOptions o;
    o.axes = 2;
    o.duration = 0.004;
    o.garbageRate = o.dropRate = o.corruptRate = 0.1;
    std::ostringstream cap;
    encoder::writeCapture(cap, encoder::generateCapture(o).transfers);
    f.push_back({"encoder-capture", ".txt", {cap.str()}, [](const std::string& p) {
                   std::ifstream in(p, std::ios::binary);
                   (void)encoder::readCapture(in, p);
                 }});
  }
  f.push_back({"io-names", ".json", resourceFiles("io", ".json"), [](const std::string& p) { (void)link::loadIoNames(p); }});
  f.push_back({"scene", ".json",
               {R"({
  "robot": "rv2f",
  "q": [0, 0.2, 1.4, 0, 0.7, 0],
  "noise": 2.0,
  "gain": 1.1,
  "seed": 7,
  "spheres": [{"centre": [0.35, -0.1, 0.05], "radius": 0.04, "colour": [40, 40, 220]}],
  "boxes": [{"centre": [0.3, 0.2, 0.03], "half_size": [0.03, 0.03, 0.03], "colour": [200, 60, 30]}]
})",
                R"({
  "robot": "rv2f",
  "light": [-0.6, 0.3, 0.75],
  "ambient": 0.3,
  "shadows": true,
  "table": true,
  "table_colour": [128, 128, 128],
  "table_texture": 6,
  "blur": 0.6,
  "gain_drift": 0.05,
  "spheres": [{"centre": [0.45, -0.25, 0.04], "radius": 0.04, "colour": [40, 40, 200]}]
})"},
               [](const std::string& p) { (void)vision::loadSceneFile(p); }});
  {
    ident::PolyModel m;
    m.A = Eigen::Vector3d(1.0, -1.6, 0.64);
    m.B = Eigen::Vector2d(0.0, 0.04);
    m.dt = 3.5e-3;
    m.u0 = 0.1;
    m.y0 = 0.2;
    f.push_back({"axis-model", ".json", {ident::toJson(m).dump(2)}, [](const std::string& p) { (void)ident::loadAxisModelFile(p, 0); }});
  }
  {
    // Parsed, then planned on its robot when it is small enough to plan at once.
    std::vector<std::string> seeds = resourceFiles("programs", ".json");
    seeds.push_back(R"({"format": "wb-program/1", "robot": "rv2f",
 "points": {"a": {"q": [0, 0.2, 1.4, 0, 0.7, 0]}, "b": {"q": [0.3, 0.1, 1.2, 0, 0.9, 0.2]},
            "c": {"pose": {"x": 0.3, "y": 0.05, "z": 0.3, "roll": 3.14159, "pitch": 0, "yaw": 3.14159}, "config": {"elbow": "up"}}},
 "steps": [{"move": "joint", "to": "a", "speed": 0.4, "blend_m": 0.01}, {"move": "joint", "to": "b"},
           {"move": "linear", "to": "c", "speed_mps": 0.05}, {"wait_input": {"bit": 3, "value": 1, "timeout_s": 1}},
           {"move": "circular", "via": "a", "to": "b", "speed_mps": 0.1}]})");
    f.push_back({"program", ".json", seeds, [](const std::string& p) {
                   const program::Program prog = program::loadProgram(p);
                   // Planned coarsely (5 mm, 2° between samples): the checks, not the fine path, are fuzzed.
                   program::PlanOptions o;
                   o.cartesianStep = 5e-3;
                   o.angleStep = o.jointStep = 2 * M_PI / 180;
                   if (prog.steps.size() <= 40 && prog.points.size() <= 40) (void)program::planProgram(prog, rv2f, {}, o);
                 }});
  }
  {
    // A short recording as the recorder writes it: the CSV mutated beside its valid sidecar,
    // and the sidecar mutated beside its valid CSV. Whatever loads is summarised and cut.
    const std::string seedCsv = (dir / "seed-recording.csv").string();
    {
      record::CsvRecorder rec;
      std::string err;
      if (!rec.open(seedCsv, {"rv2f", "sim", "fuzz", 3.5e-3, 6, std::make_shared<const model::RobotModel>(rv2f)}, err))
        throw std::runtime_error(err);
      for (std::uint64_t c = 1; c <= 40; ++c) {
        engine::CycleSample s;
        s.cycle = c == 20 ? 25 : c;  // a gap, as a full ring leaves
        s.t = 0.0035 * static_cast<double>(s.cycle);
        s.dof = 6;
        for (std::size_t i = 0; i < 6; ++i) {
          s.qRef[i] = 0.1 * static_cast<double>(i) + 0.01 * s.t;
          s.q[i] = s.qRef[i] - 1e-4 * static_cast<double>(c % 7);
          s.qCmd[i] = s.qRef[i];
        }
        s.wakeLatencyNs = 20000 + 1000 * static_cast<std::int64_t>(c % 5);
        s.computeNs = 4000 + 300 * static_cast<std::int64_t>(c % 3);
        rec.write(s);
      }
      rec.close("the fuzz seed is complete");
    }
    const std::string csvText = readText(seedCsv), sideText = readText(seedCsv + ".json");
    auto use = [](const std::string& csv) {
      const record::Recording r = record::loadRecording(csv);
      for (const auto& pr : r.problems) (void)r.describe(pr);
      const record::RecordingSummary sum = record::summarize(r);
      if (r.rows() > 0 && r.find("t_s") >= 0) (void)record::cutRecording(csv, 0.01, 0.1, csv + ".cut.csv");
      (void)sum;
    };
    f.push_back({"recording", ".csv", {csvText}, [sideText, use](const std::string& p) {
                   std::ofstream(p + ".json", std::ios::binary | std::ios::trunc) << sideText;
                   use(p);
                 }});
    f.push_back({"recording-sidecar", ".json", {sideText}, [csvText, use](const std::string& p) {
                   const std::string csv = p.substr(0, p.size() - 5);  // the sidecar is <csv>.json
                   std::ofstream(csv, std::ios::binary | std::ios::trunc) << csvText;
                   use(csv);
                 }});
  }
  {
    // A session naming shipped files by absolute path (the case file lives in a temporary
    // folder); every part is there, so mutations reach every section's reader.
    const std::string res = WB_RESOURCE_DIR;
    const std::string seed = R"({"format": "wb-session/1", "saved_by": "fuzz",
 "robot": {"file": ")" + res + R"(/robots/rv2f.json"}, "joints_rad": [0, 0.2, 1.4, 0, 0.7, 0],
 "trajectory": {"path": {"type": "helix", "centre": [0.3, 0, 0.3], "a": 0.05, "b": 0.05, "pitch": 0.02, "duration": 4},
                "knots": 11, "placement": "time", "methods": ["spline3", "ptp5"]},
 "program": ")" + res + R"(/programs/rv2f-pick-and-place.wbprog.json",
 "cameras": {"sources": [{"kind": "synthetic", "location": "", "mode": "320x240@50"},
                         {"kind": "file", "location": ")" + res + R"(/robots/rv2f.json", "mode": "320x240@30"}],
             "synthetic_obstacles": [[0.35, 0.25, 0.06, 0.05]]},
 "explorer": {"controller": "computed-torque-pd", "horizon": "20ms", "bandwidth_rad_s": 30, "period_ms": 1,
              "spheres": [[0.4, 0.1, 0.3, 0.05]]},
 "identification": {"source": "file", "axis": 2, "signal": "prbs", "amplitude": 0.1, "duration_s": 10, "period_ms": 3.5,
                    "split": 0.7, "data_file": ")" + res + R"(/robots/rv2f.json", "time_column": "t", "input_column": "u",
                    "output_column": "y", "structure": "armax", "orders": [2, 2, 1, 1, 1, 1], "epochs": 10, "hidden": "8",
                    "models": [{"cells": ["arx", "91.2"], "model": {"type": "arx", "A": [1, -0.5], "B": [0, 0.5]}}],
                    "current": 0},
 "layout": "AAAA/wAAAAD9AAAAAg=="})";
    f.push_back({"session", ".wbsession", {seed}, [](const std::string& p) {
                   const session::LoadedSession s = session::loadSession(p);
                   // A part left out must say which file and why, as a refusal does.
                   for (const auto& pr : s.problems)
                     if (pr.find(p) == std::string::npos || pr.size() < p.size() + 4 || !util::isPrintable(pr)) {
                       std::cerr << "a problem that does not name the file or a reason: " << util::printable(pr, 300) << "\n";
                       throw ProblemUnnamed{};  // not a std::exception: the case fails and is kept
                     }
                   std::string error;
                   if (!session::saveSession(s.session, p + ".again", error)) throw std::runtime_error(p + ": " + error);
                   (void)session::loadSession(p + ".again");  // what was accepted is written and read back
                 }});
  }
  return f;
}

// A refusal's shape: numbers and quoted text folded, so "joint 3" and "joint 4" count once.
std::string shapeOf(const std::string& msg, const std::string& path) {
  std::string s = msg;
  for (std::size_t p; (p = s.find(path)) != std::string::npos;) s.replace(p, path.size(), "FILE");
  std::string out;
  bool quoted = false;
  for (std::size_t i = 0; i < s.size() && out.size() < 160; ++i) {
    const char c = s[i];
    if (c == '\'') {
      quoted = !quoted;
      out += "'…'";
      continue;
    }
    if (quoted) continue;
    if (std::isdigit(static_cast<unsigned char>(c))) {
      if (out.empty() || out.back() != '#') out += '#';
      continue;
    }
    out += c;
  }
  return out;
}

int fuzz(const Format& f, const fs::path& dir, long cases, unsigned long long seed) {
  const std::string path = (dir / ("case" + f.extension)).string();
  Rng rng(seed);
  long accepted = 0, refused = 0;
  std::set<std::string> messages, shapes;
  double slowest = 0;
  for (long k = 0; k < cases; ++k) {
    std::string text = f.seeds[pick(rng, f.seeds.size())];
    for (int m = 1 + static_cast<int>(pick(rng, 3)); m > 0; --m) mutateOnce(text, rng);
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.write(text.data(), static_cast<std::streamsize>(text.size()));
    }
    std::string failure;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      f.load(path);
      ++accepted;
    } catch (const std::exception& e) {
      ++refused;
      const std::string msg = e.what();
      if (msg.find(path) == std::string::npos) failure = "the refusal does not name the file: " + util::printable(msg, 300);
      else if (msg.size() < path.size() + 4) failure = "the refusal gives no reason: " + msg;
      else if (!util::isPrintable(msg)) failure = "the refusal is not printable UTF-8: " + util::printable(msg, 300);
      else if (msg.size() > 8192) failure = "the refusal is " + std::to_string(msg.size()) + " bytes long";
      if (messages.size() < 200000) messages.insert(msg);
      shapes.insert(shapeOf(msg, path));
    } catch (...) {
      failure = "something that is not a std::exception escaped";
    }
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    slowest = std::max(slowest, took);
    if (failure.empty() && took > kHangSeconds) failure = "took " + std::to_string(took) + " s (a hang)";
    if (!failure.empty()) {
      const std::string keep = "fuzz-failure-" + f.name + ".bin";
      std::ofstream(keep, std::ios::binary).write(text.data(), static_cast<std::streamsize>(text.size()));
      std::cerr << "fuzz_formats: " << f.name << ": case " << k << " (seed " << seed << "): " << failure << " (input kept as "
                << fs::absolute(keep).string() << ")\n";
      return 1;
    }
  }
  std::printf("fuzz_formats: %-15s %7ld cases, %7ld accepted, %7ld refused, %6zu distinct messages, %4zu distinct shapes, slowest %.3f s\n",
              f.name.c_str(), cases, accepted, refused, messages.size(), shapes.size(), slowest);
  if (std::getenv("WB_FUZZ_SHAPES"))
    for (const auto& s : shapes) std::printf("  %s\n", s.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string which = argc > 1 ? argv[1] : "all";
  const long cases = argc > 2 ? std::atol(argv[2]) : 10000;
  const unsigned long long seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1;
  const fs::path dir = fs::temp_directory_path() / ("wb-fuzz-" + which + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  int rc = 0;
  bool found = false;
  for (const Format& f : formats(dir)) {
    if (which != "all" && which != f.name) continue;
    found = true;
    rc |= fuzz(f, dir, cases, seed);
  }
  fs::remove_all(dir);
  if (!found) {
    std::cerr << "fuzz_formats: unknown format '" << which << "'\n";
    return 2;
  }
  return rc;
}
