// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <stdexcept>
#include <string>

namespace wb::model {

/// A robot description that cannot be used. what() reads "<file>: <json path>: <reason>".
class ModelError : public std::runtime_error {
 public:
  ModelError(std::string file, std::string jsonPath, std::string reason)
      : std::runtime_error(compose(file, jsonPath, reason)),
        file_(std::move(file)), jsonPath_(std::move(jsonPath)), reason_(std::move(reason)) {}
  const std::string& file() const { return file_; }
  const std::string& jsonPath() const { return jsonPath_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string compose(const std::string& f, const std::string& p, const std::string& r) {
    return (f.empty() ? std::string("<robot>") : f) + ": " + (p.empty() ? "" : p + ": ") + r;
  }
  std::string file_, jsonPath_, reason_;
};

}  // namespace wb::model
