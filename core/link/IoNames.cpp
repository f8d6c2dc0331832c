// SPDX-License-Identifier: Apache-2.0
#include "link/IoNames.hpp"

#include <charconv>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "util/Error.hpp"

namespace wb::link {

IoNames parseIoNames(const std::string& jsonText, const std::string& origin) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(jsonText);
  } catch (const nlohmann::json::exception& e) {  // parse errors, and numbers beyond a double
    throw Error(origin, {}, std::string("not valid JSON (") + e.what() + ")");
  }
  if (!doc.is_object()) throw Error(origin, {}, "expected an object with \"inputs\" and \"outputs\"");
  IoNames out;
  out.source = origin;
  for (const char* section : {"inputs", "outputs"}) {
    const auto v = doc.find(section);
    if (v == doc.end()) continue;
    if (!v->is_object()) throw Error(origin, {}, "\"" + std::string(section) + "\" must be an object of bit number to name");
    for (const auto& [key, name] : v->items()) {
      int bit = -1;
      const auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), bit);
      if (ec != std::errc() || end != key.data() + key.size() || bit < 0 || bit > 65535)
        throw Error(origin, std::string(section) + ".\"" + key + "\"", "a bit number must be 0..65535");
      if (!name.is_string()) throw Error(origin, std::string(section) + ".\"" + key + "\"", "the name must be a string");
      (section[0] == 'i' ? out.inputs : out.outputs)[bit] = name.get<std::string>();
    }
  }
  return out;
}

IoNames loadIoNames(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path, {}, "cannot be read");
  std::ostringstream text;
  text << f.rdbuf();
  return parseIoNames(text.str(), path);
}

}  // namespace wb::link
