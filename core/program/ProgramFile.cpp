// SPDX-License-Identifier: Apache-2.0
#include "program/ProgramFile.hpp"

#include <cstdio>
#include <fstream>
#include <set>
#include <unordered_set>
#include <sstream>
#include <vector>

#include "util/JsonReader.hpp"
#include "util/TextFile.hpp"
#include "util/Printable.hpp"

namespace wb::program {
namespace {

using json = nlohmann::ordered_json;
using Reader = util::JsonReader<ProgramError, json>;

constexpr std::size_t kMaxText = 64u << 20;  // a program is small; refuse what cannot be one

Configuration readConfig(const Reader& r) {
  r.allowOnly({"shoulder", "elbow", "wrist"});
  Configuration c;
  auto tag = [&](const char* key, const char* a, const char* b) {
    if (!r.has(key)) return std::string();
    const Reader t = r.at(key);
    const std::string v = t.string();
    if (v != a && v != b) t.fail(std::string("expected \"") + a + "\" or \"" + b + "\", got \"" + v + "\"");
    return v;
  };
  c.shoulder = tag("shoulder", "front", "back");
  c.elbow = tag("elbow", "up", "down");
  c.wrist = tag("wrist", "noflip", "flip");
  return c;
}

Point readPoint(const Reader& r, const std::string& name) {
  Point p;
  p.name = name;
  if (name.empty()) r.fail("a point needs a name");
  r.allowOnly({"q", "pose", "config"});
  if (r.has("q") == r.has("pose")) r.fail("give either \"q\" (joint point) or \"pose\" (Cartesian point)");
  if (r.has("q")) {
    if (r.has("config")) r.at("config").fail("a joint point has no configuration (its joints are the configuration)");
    p.kind = Point::Kind::Joint;
    const Reader q = r.at("q");
    if (q.arraySize() == 0 || q.arraySize() > 16) q.fail("expected 1 to 16 joint values, got " + std::to_string(q.arraySize()));
    p.q = q.vector();
    return p;
  }
  p.kind = Point::Kind::Cartesian;
  const Reader pose = r.at("pose");
  pose.allowOnly({"x", "y", "z", "roll", "pitch", "yaw"});
  p.xyz = {pose.at("x").number(), pose.at("y").number(), pose.at("z").number()};
  p.rpy = {pose.numberOr("roll", 0), pose.numberOr("pitch", 0), pose.numberOr("yaw", 0)};
  if (r.has("config")) p.config = readConfig(r.at("config"));
  return p;
}

using Names = std::unordered_set<std::string>;  // a set: a big file is not quadratic to read

std::string pointName(const Reader& r, const Names& names) {
  const std::string n = r.string();
  if (!names.count(n)) r.fail("no point named \"" + n + "\" in \"points\"");
  return n;
}

Step readStep(const Reader& r, const Names& prog) {
  Step s;
  if (!r.raw().is_object()) r.fail(std::string("expected an object, got ") + r.raw().type_name());
  const int kinds = r.has("move") + r.has("wait_s") + r.has("set_output") + r.has("wait_input");
  if (kinds != 1) r.fail("a step is exactly one of \"move\", \"wait_s\", \"set_output\" or \"wait_input\"");
  if (r.has("move")) {
    const Reader m = r.at("move");
    const std::string kind = m.string();
    if (kind == "joint") {
      r.allowOnly({"move", "to", "speed", "blend_m"});
      s.kind = Step::Kind::MoveJoint;
      s.speed = r.has("speed") ? r.at("speed").numberIn(0, 1, true) : 0.5;
    } else if (kind == "linear" || kind == "circular") {
      if (kind == "linear") r.allowOnly({"move", "to", "speed_mps", "blend_m"});
      else r.allowOnly({"move", "via", "to", "speed_mps", "blend_m"});
      s.kind = kind == "linear" ? Step::Kind::MoveLinear : Step::Kind::MoveCircular;
      s.speedMps = r.has("speed_mps") ? r.at("speed_mps").numberIn(0, 10, true) : 0.1;
      if (s.kind == Step::Kind::MoveCircular) s.via = pointName(r.at("via"), prog);
    } else {
      m.fail("unknown move \"" + kind + "\" (joint, linear or circular)");
    }
    s.to = pointName(r.at("to"), prog);
    s.blendM = r.has("blend_m") ? r.at("blend_m").numberIn(0, 10) : 0;
    return s;
  }
  if (r.has("wait_s")) {
    r.allowOnly({"wait_s"});
    s.kind = Step::Kind::Wait;
    s.seconds = r.at("wait_s").numberIn(0, 86400);
    return s;
  }
  const bool out = r.has("set_output");
  r.allowOnly({out ? "set_output" : "wait_input"});
  const Reader io = r.at(out ? "set_output" : "wait_input");
  if (out) io.allowOnly({"bit", "value"});
  else io.allowOnly({"bit", "value", "timeout_s"});
  s.kind = out ? Step::Kind::SetOutput : Step::Kind::WaitInput;
  s.bit = io.at("bit").integerIn(0, kMaxIoBit);
  s.value = io.at("value").integerIn(0, 1);
  if (!out) s.seconds = io.has("timeout_s") ? io.at("timeout_s").numberIn(0, 86400) : 0;
  return s;
}

}  // namespace

Program parseProgram(const std::string& text, const std::string& origin) {
  if (text.size() > kMaxText) throw ProgramError(origin, "", "larger than 64 MB: not a program file");
  const json doc = util::parseRefusingDuplicates<ProgramError, json>(text, origin);
  const Reader root(doc, "", origin);
  if (!doc.is_object()) root.fail(std::string("expected an object, got ") + doc.type_name());
  root.allowOnly({"format", "robot", "points", "steps"});
  const Reader fmt = root.at("format");
  const std::string f = fmt.string();
  if (f != kProgramFormat) {
    if (f.rfind("wb-program/", 0) == 0)
      fmt.fail("\"" + f + "\" is a format this workbench does not read (it reads " + kProgramFormat + ")");
    fmt.fail("\"" + f + "\" is not a program file format (expected " + kProgramFormat + ")");
  }
  Program p;
  p.robot = root.at("robot").string();
  if (p.robot.empty()) root.at("robot").fail("the robot's name is empty");
  if (!util::isPrintable(p.robot)) root.at("robot").fail("the robot's name must be text without control characters");
  const Reader pts = root.at("points");
  if (!pts.raw().is_object()) pts.fail(std::string("expected an object of named points, got ") + pts.raw().type_name());
  Names names;
  for (auto it = pts.raw().begin(); it != pts.raw().end(); ++it) {
    const Reader pr(it.value(), pts.path() + "/" + it.key(), origin);
    // Names go into the window, the 3D view and MELFA-BASIC comment lines: text only.
    if (!util::isPrintable(it.key())) pr.fail("a point's name must be text without control characters");
    p.points.push_back(readPoint(pr, it.key()));
    names.insert(it.key());
  }
  const Reader steps = root.at("steps");
  const std::size_t n = steps.arraySize();
  p.steps.reserve(n);
  for (std::size_t i = 0; i < n; ++i) p.steps.push_back(readStep(steps.at(i), names));
  return p;
}

Program loadProgram(const std::string& path) {
  return parseProgram(util::readTextFile<ProgramError>(path, kMaxText, "a program file"), path);
}

std::string programToJson(const Program& p) {
  json j;
  j["format"] = kProgramFormat;
  j["robot"] = p.robot;
  json pts = json::object();
  for (const Point& pt : p.points) {
    json o;
    if (pt.kind == Point::Kind::Joint) {
      o["q"] = std::vector<double>(pt.q.data(), pt.q.data() + pt.q.size());
    } else {
      o["pose"] = {{"x", pt.xyz.x()}, {"y", pt.xyz.y()}, {"z", pt.xyz.z()},
                   {"roll", pt.rpy.x()}, {"pitch", pt.rpy.y()}, {"yaw", pt.rpy.z()}};
      if (!pt.config.empty()) {
        json c = json::object();
        if (!pt.config.shoulder.empty()) c["shoulder"] = pt.config.shoulder;
        if (!pt.config.elbow.empty()) c["elbow"] = pt.config.elbow;
        if (!pt.config.wrist.empty()) c["wrist"] = pt.config.wrist;
        o["config"] = c;
      }
    }
    pts[pt.name] = o;
  }
  j["points"] = pts;
  json steps = json::array();
  for (const Step& s : p.steps) {
    json o;
    switch (s.kind) {
      case Step::Kind::MoveJoint:
        o = {{"move", "joint"}, {"to", s.to}, {"speed", s.speed}, {"blend_m", s.blendM}};
        break;
      case Step::Kind::MoveLinear:
        o = {{"move", "linear"}, {"to", s.to}, {"speed_mps", s.speedMps}, {"blend_m", s.blendM}};
        break;
      case Step::Kind::MoveCircular:
        o = {{"move", "circular"}, {"via", s.via}, {"to", s.to}, {"speed_mps", s.speedMps}, {"blend_m", s.blendM}};
        break;
      case Step::Kind::Wait: o = {{"wait_s", s.seconds}}; break;
      case Step::Kind::SetOutput: o = {{"set_output", {{"bit", s.bit}, {"value", s.value}}}}; break;
      case Step::Kind::WaitInput:
        o = {{"wait_input", {{"bit", s.bit}, {"value", s.value}, {"timeout_s", s.seconds}}}};
        break;
    }
    steps.push_back(o);
  }
  j["steps"] = steps;
  return j.dump(2) + "\n";
}

bool saveProgram(const Program& p, const std::string& path, std::string& error) {
  return util::writeFileAtomically(path, programToJson(p), error);
}

}  // namespace wb::program
