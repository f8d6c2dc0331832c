// SPDX-License-Identifier: Apache-2.0
#include "trajectory/Preset.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "util/SearchPath.hpp"

namespace wb::trajectory {
namespace fs = std::filesystem;
using nlohmann::json;

std::shared_ptr<CartesianPath> makePath(const PathSpec& s) {
  if (s.type == "line") return std::make_shared<LinePath>(s.start, s.end, s.duration);
  if (s.type == "helix") return std::make_shared<HelixPath>(s.centre, s.a, s.b, s.pitch, s.duration);
  if (s.type == "ellipse") return std::make_shared<EllipsePath>(s.centre, s.u, s.v, s.a, s.b, s.duration);
  throw std::invalid_argument("unknown path type '" + s.type + "' (line, helix or ellipse)");
}

namespace {

std::vector<std::string> presetDirs() { return util::resourceSearchPath("WB_PRESET_PATH", "presets"); }

Preset parse(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw TrajectoryError(file + ": cannot open file");
  json d;
  try {
    d = json::parse(in);
  } catch (const std::exception& e) {
    throw TrajectoryError(file + ": not valid JSON: " + e.what());
  }
  auto fail = [&](const std::string& path, const std::string& why) -> TrajectoryError {
    return TrajectoryError(file + ": " + path + ": " + why);
  };
  auto num = [&](const json& o, const char* key, const std::string& path) {
    if (!o.contains(key)) throw fail(path + "/" + key, "missing required field");
    if (!o[key].is_number()) throw fail(path + "/" + key, "expected a number");
    return o[key].get<double>();
  };
  auto str = [&](const json& o, const char* key, const std::string& fallback, const std::string& path) {
    if (!o.contains(key)) return fallback;
    if (!o[key].is_string()) throw fail(path + "/" + key, "expected a string");
    return o[key].get<std::string>();
  };
  auto vec = [&](const json& o, const char* key, const std::string& path) {
    if (!o.contains(key)) throw fail(path + "/" + key, "missing required field");
    const json& a = o[key];
    if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number())
      throw fail(path + "/" + key, "expected 3 numbers [m]");
    return Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
  };
  if (!d.is_object()) throw fail("/", "expected an object");
  Preset p;
  p.file = file;
  p.name = str(d, "name", fs::path(file).stem().string(), "");
  p.robot = str(d, "robot", "", "");
  p.source = str(d, "source", "", "");
  if (!d.contains("path") || !d["path"].is_object()) throw fail("/path", "missing required object");
  const json& pj = d["path"];
  p.path.type = str(pj, "type", "", "/path");
  p.path.duration = num(pj, "duration", "/path");
  if (p.path.type == "line") {
    p.path.start = vec(pj, "start", "/path");
    p.path.end = vec(pj, "end", "/path");
  } else if (p.path.type == "helix" || p.path.type == "ellipse") {
    p.path.centre = vec(pj, "centre", "/path");
    p.path.a = num(pj, "a", "/path");
    p.path.b = num(pj, "b", "/path");
    if (p.path.type == "helix") p.path.pitch = num(pj, "pitch", "/path");
    else p.path.u = vec(pj, "u", "/path"), p.path.v = vec(pj, "v", "/path");
  } else {
    throw fail("/path/type", "unknown path type '" + p.path.type + "' (line, helix or ellipse)");
  }
  try {
    makePath(p.path);
  } catch (const std::invalid_argument& e) {
    throw fail("/path", e.what());
  }
  if (d.contains("knots")) {
    if (!d["knots"].is_number_integer() || d["knots"].get<int>() < 2) throw fail("/knots", "expected a whole number >= 2");
    p.knots = d["knots"].get<int>();
  }
  if (d.contains("placement") && !parsePlacement(str(d, "placement", "", ""), p.placement))
    throw fail("/placement", "expected 'time' or 'curvature'");
  return p;
}

}  // namespace

Preset loadPreset(const std::string& nameOrPath, const std::string& robot) {
  if (nameOrPath.find('/') != std::string::npos || fs::path(nameOrPath).extension() == ".json") return parse(nameOrPath);
  for (const auto& d : presetDirs())
    for (const std::string& stem : {robot + "-" + nameOrPath, nameOrPath}) {
      const fs::path p = fs::path(d) / (stem + ".json");
      std::error_code ec;
      if (fs::exists(p, ec)) return parse(p.string());
    }
  std::string known;
  for (const auto& n : listPresets()) known += (known.empty() ? "" : ", ") + n;
  throw TrajectoryError("preset '" + nameOrPath + "' not found for robot " + robot + " (presets: " + known + ")");
}

std::vector<std::string> listPresets() {
  std::set<std::string> names;
  for (const auto& d : presetDirs()) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(d, ec))
      if (e.path().extension() == ".json") names.insert(e.path().stem().string());
  }
  return {names.begin(), names.end()};
}

}  // namespace wb::trajectory
