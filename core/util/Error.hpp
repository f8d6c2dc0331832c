// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one error shape of core. Everything that refuses input (a robot file, a data file, a
// camera file, a scene, knots, gains) throws a wb::Error or a type derived from it, whose
// what() reads "<file>: <field>: <reason>" with the parts that apply, so the GUI and the CLI
// can show it as it is and a test can check each part. Programming errors (a wrong index
// from our own code) stay std::invalid_argument / std::logic_error.
// Each part is passed through util::printable: a reason that quotes a file's bytes stays
// valid UTF-8 without control characters, and bounded, so JSON and the GUI can carry it.
#include <stdexcept>
#include <string>

#include "util/Printable.hpp"

namespace wb {

class Error : public std::runtime_error {
 public:
  explicit Error(std::string reason) : Error({}, {}, std::move(reason)) {}
  Error(std::string file, std::string field, std::string reason)
      : Error(Parts{util::printable(file), util::printable(field), util::printable(reason)}) {}
  /// The file (or input) refused; empty when there is none.
  const std::string& file() const { return file_; }
  /// Where in it: a JSON path, a line, a column, an option; may be empty.
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  struct Parts {
    std::string file, field, reason;
  };
  explicit Error(Parts p)
      : std::runtime_error(compose(p.file, p.field, p.reason)), file_(std::move(p.file)), field_(std::move(p.field)),
        reason_(std::move(p.reason)) {}
  static std::string compose(const std::string& f, const std::string& w, const std::string& r) {
    std::string s;
    if (!f.empty()) s += f + ": ";
    if (!w.empty()) s += w + ": ";
    return s + r;
  }
  std::string file_, field_, reason_;
};

}  // namespace wb
