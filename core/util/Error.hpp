// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one error shape of core. Everything that refuses input (a robot file, a data file, a
// camera file, a scene, knots, gains) throws a wb::Error or a type derived from it, whose
// what() reads "<file>: <field>: <reason>" with the parts that apply, so the GUI and the CLI
// can show it as it is and a test can check each part. Programming errors (a wrong index
// from our own code) stay std::invalid_argument / std::logic_error.
#include <stdexcept>
#include <string>

namespace wb {

class Error : public std::runtime_error {
 public:
  explicit Error(std::string reason) : Error({}, {}, std::move(reason)) {}
  Error(std::string file, std::string field, std::string reason)
      : std::runtime_error(compose(file, field, reason)), file_(std::move(file)), field_(std::move(field)),
        reason_(std::move(reason)) {}
  /// The file (or input) refused; empty when there is none.
  const std::string& file() const { return file_; }
  /// Where in it: a JSON path, a line, a column, an option; may be empty.
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string compose(const std::string& f, const std::string& w, const std::string& r) {
    std::string s;
    if (!f.empty()) s += f + ": ";
    if (!w.empty()) s += w + ": ";
    return s + r;
  }
  std::string file_, field_, reason_;
};

}  // namespace wb
