// SPDX-License-Identifier: Apache-2.0
#pragma once
// Walks a parsed JSON document keeping the JSON path, so every refusal of a data file
// (robot, program, session...) names the file, the path and the reason the same way.
// Header-only: the folders that read JSON link nlohmann-json themselves.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace wb::util {

/// ErrorT(file, jsonPath, reason) is thrown on every refusal.
template <class ErrorT, class Json = nlohmann::json>
class JsonReader {
 public:
  JsonReader(const Json& j, std::string path, const std::string& file) : j_(j), path_(std::move(path)), file_(file) {}

  [[noreturn]] void fail(const std::string& reason) const { throw ErrorT(file_, path_, reason); }
  const std::string& path() const { return path_; }
  const Json& raw() const { return j_; }
  bool has(const char* key) const { return j_.is_object() && j_.contains(key); }

  JsonReader at(const char* key) const {
    if (!j_.is_object()) fail(std::string("expected an object, got ") + j_.type_name());
    auto it = j_.find(key);
    if (it == j_.end()) JsonReader(j_, path_ + "/" + key, file_).fail("missing required field");
    return JsonReader(*it, path_ + "/" + key, file_);
  }
  JsonReader at(int i) const { return at(static_cast<std::size_t>(i)); }
  JsonReader at(std::size_t i) const { return JsonReader(j_.at(i), path_ + "/" + std::to_string(i), file_); }

  /// Refuse keys not in `keys` ("comment", "note" and keys starting with '_' are always allowed).
  void allowOnly(std::initializer_list<const char*> keys) const {
    if (!j_.is_object()) fail(std::string("expected an object, got ") + j_.type_name());
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      const std::string& k = it.key();
      if (k == "comment" || k == "note" || k.rfind('_', 0) == 0) continue;
      if (std::none_of(keys.begin(), keys.end(), [&](const char* a) { return k == a; }))
        JsonReader(*it, path_ + "/" + k, file_).fail("unknown field (a typo?)");
    }
  }

  double number() const {
    if (!j_.is_number()) fail(std::string("expected a number, got ") + j_.type_name());
    const double v = j_.template get<double>();
    if (!std::isfinite(v)) fail("number is not finite");
    return v;
  }
  /// A number in [lo, hi] (or (lo, hi] with openLow); the message names the range.
  double numberIn(double lo, double hi, bool openLow = false) const {
    const double v = number();
    if (v < lo || v > hi || (openLow && v == lo))
      fail("must be in " + std::string(openLow ? "(" : "[") + trimmed(lo) + ", " + trimmed(hi) + "], got " + trimmed(v));
    return v;
  }
  /// A whole number in [lo, hi].
  int integerIn(int lo, int hi) const {
    const double v = number();
    if (v != std::floor(v) || v < lo || v > hi)
      fail("must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + trimmed(v));
    return static_cast<int>(v);
  }
  std::string string() const {
    if (!j_.is_string()) fail(std::string("expected a string, got ") + j_.type_name());
    return j_.template get<std::string>();
  }
  std::size_t arraySize() const {
    if (!j_.is_array()) fail(std::string("expected an array, got ") + j_.type_name());
    return j_.size();
  }
  Eigen::Vector3d vec3() const {
    if (arraySize() != 3) fail("expected 3 numbers, got " + std::to_string(j_.size()));
    return {at(0).number(), at(1).number(), at(2).number()};
  }
  Eigen::VectorXd vector() const {
    const std::size_t n = arraySize();
    Eigen::VectorXd v(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) v[static_cast<Eigen::Index>(i)] = at(i).number();
    return v;
  }
  double numberOr(const char* key, double dflt) const { return has(key) ? at(key).number() : dflt; }
  std::string stringOr(const char* key, const std::string& dflt) const { return has(key) ? at(key).string() : dflt; }

 private:
  static std::string trimmed(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
  }
  const Json& j_;
  std::string path_;
  const std::string& file_;
};

/// Parse `text`, refusing a key that appears twice in one object (the parser would keep the
/// last silently). Throws ErrorT(origin, "", reason) for invalid JSON and for a duplicate.
template <class ErrorT, class Json = nlohmann::json>
Json parseRefusingDuplicates(const std::string& text, const std::string& origin) {
  std::vector<std::set<std::string>> open;
  std::string duplicate;
  auto cb = [&](int /*depth*/, typename Json::parse_event_t ev, Json& parsed) {
    if (ev == Json::parse_event_t::object_start) open.emplace_back();
    else if (ev == Json::parse_event_t::object_end && !open.empty()) open.pop_back();
    else if (ev == Json::parse_event_t::key && !open.empty() && duplicate.empty() &&
             !open.back().insert(parsed.template get<std::string>()).second)
      duplicate = parsed.template get<std::string>();
    return true;
  };
  Json doc;
  try {
    doc = Json::parse(text, cb);
  } catch (const typename Json::exception& e) {
    throw ErrorT(origin, "", std::string("not valid JSON: ") + e.what());
  }
  if (!duplicate.empty()) throw ErrorT(origin, "", "the key \"" + duplicate + "\" appears twice in one object");
  return doc;
}

}  // namespace wb::util
