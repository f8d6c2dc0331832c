// SPDX-License-Identifier: Apache-2.0
#include "vision/SceneFile.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace wb::vision {
namespace {

using nlohmann::json;

struct Reader {
  const std::string& file;
  [[noreturn]] void fail(const std::string& where, const std::string& why) const { throw SceneFileError(file, where, why); }

  Eigen::Vector3d vec3(const json& j, const std::string& where) const {
    if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
      fail(where, "want [x, y, z] in m");
    return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
  }

  cv::Scalar colour(const json& parent, const std::string& where, cv::Scalar fallback) const {
    if (!parent.contains("colour")) return fallback;
    const json& j = parent["colour"];
    if (!j.is_array() || j.size() != 3) fail(where, "want [b, g, r] in 0..255");
    cv::Scalar c;
    for (int k = 0; k < 3; ++k) {
      if (!j[k].is_number() || !(j[k].get<double>() >= 0 && j[k].get<double>() <= 255)) fail(where, "want [b, g, r] in 0..255");
      c[k] = j[k].get<double>();
    }
    return c;
  }

  const json& array(const json& root, const char* key) const {
    static const json empty = json::array();
    if (!root.contains(key)) return empty;
    if (!root[key].is_array()) fail(std::string("/") + key, "want an array");
    return root[key];
  }
};

}  // namespace

SceneFile parseSceneFile(const std::string& text, const std::string& name) {
  const Reader r{name};
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    r.fail("", std::string("not JSON (") + e.what() + ")");
  }
  if (!j.is_object()) r.fail("", "want a JSON object");
  SceneFile s;
  if (j.contains("robot")) {
    if (!j["robot"].is_string()) r.fail("/robot", "want a robot name or file");
    s.robot = j["robot"].get<std::string>();
  }
  if (j.contains("q")) {
    if (!j["q"].is_array()) r.fail("/q", "want the joints [rad] as an array");
    for (const auto& v : j["q"]) {
      if (!v.is_number()) r.fail("/q", "want numbers");
      s.q.push_back(v.get<double>());
    }
  }
  if (j.contains("noise")) {
    if (!j["noise"].is_number() || !(j["noise"].get<double>() >= 0)) r.fail("/noise", "want grey levels >= 0");
    s.noise = j["noise"].get<double>();
  }
  if (j.contains("gain")) {
    if (!j["gain"].is_number() || !(j["gain"].get<double>() > 0)) r.fail("/gain", "want a factor > 0");
    s.gain = j["gain"].get<double>();
  }
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned()) r.fail("/seed", "want a non-negative integer");
    s.seed = j["seed"].get<unsigned>();
  }
  auto number = [&](const char* key, double lo, double hi, const char* want) {
    const std::string w = std::string("/") + key;
    if (!j[key].is_number() || !(j[key].get<double>() >= lo && j[key].get<double>() <= hi)) r.fail(w, want);
    return j[key].get<double>();
  };
  auto flag = [&](const char* key) {
    if (!j[key].is_boolean()) r.fail(std::string("/") + key, "want true or false");
    return j[key].get<bool>();
  };
  if (j.contains("light")) {
    s.lighting.enabled = true;
    s.lighting.toLight = r.vec3(j["light"], "/light");
    if (!(s.lighting.toLight.norm() > 0) || !(s.lighting.toLight.z() > 0))
      r.fail("/light", "want a direction towards the light with z > 0 (the light above the table)");
  }
  if (j.contains("ambient")) s.lighting.ambient = number("ambient", 0, 1, "want a share of light in 0..1");
  if (j.contains("shadows")) s.lighting.shadows = flag("shadows");
  if (j.contains("table")) s.table = flag("table");
  if (j.contains("table_colour")) {
    json holder = json::object();
    holder["colour"] = j["table_colour"];
    s.tableColour = r.colour(holder, "/table_colour", s.tableColour);
  }
  if (j.contains("table_texture")) s.tableTexture = number("table_texture", 0, 60, "want a grain of 0..60 grey levels");
  if (j.contains("blur")) s.blur = number("blur", 0, 10, "want a blur of 0..10 px");
  if (j.contains("gain_drift")) s.gainDrift = number("gain_drift", 0, 0.5, "want a drift of 0..0.5 of the gain");
  const json& spheres = r.array(j, "spheres");
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const std::string w = "/spheres/" + std::to_string(i);
    const json& e = spheres[i];
    if (!e.is_object() || !e.contains("centre") || !e.contains("radius"))
      r.fail(w, "want {\"centre\": [x, y, z], \"radius\": r}");
    SceneSphere sp;
    sp.centre = r.vec3(e["centre"], w + "/centre");
    if (!e["radius"].is_number() || !(e["radius"].get<double>() > 0)) r.fail(w + "/radius", "want a radius > 0 m");
    sp.radius = e["radius"].get<double>();
    sp.colour = r.colour(e, w + "/colour", sp.colour);
    s.spheres.push_back(sp);
  }
  const json& boxes = r.array(j, "boxes");
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const std::string w = "/boxes/" + std::to_string(i);
    const json& e = boxes[i];
    if (!e.is_object() || !e.contains("centre") || !e.contains("half_size"))
      r.fail(w, "want {\"centre\": [x, y, z], \"half_size\": [hx, hy, hz]}");
    SceneBox b;
    b.centre = r.vec3(e["centre"], w + "/centre");
    b.halfSize = r.vec3(e["half_size"], w + "/half_size");
    if (!(b.halfSize.minCoeff() > 0)) r.fail(w + "/half_size", "want sizes > 0 m");
    b.colour = r.colour(e, w + "/colour", b.colour);
    s.boxes.push_back(b);
  }
  return s;
}

SceneOptions SceneFile::options() const {
  SceneOptions o;
  o.noise = noise;
  o.gain = gain;
  o.lighting = lighting;
  o.table = table;
  o.tableColour = tableColour;
  o.blur = blur;
  o.gainDrift = gainDrift;
  o.tableTexture = tableTexture;
  return o;
}

SceneFile loadSceneFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SceneFileError(path, "", "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return parseSceneFile(text.str(), path);
}

}  // namespace wb::vision
