// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <string>

#include "util/Error.hpp"

namespace wb::model {

/// A robot description that cannot be used. what() reads "<file>: <json path>: <reason>"
/// ("<robot>" when the description came from no file).
class ModelError : public Error {
 public:
  ModelError(std::string file, std::string jsonPath, std::string reason)
      : Error(file.empty() ? std::string("<robot>") : std::move(file), std::move(jsonPath), std::move(reason)) {}
  const std::string& jsonPath() const { return field(); }
};

}  // namespace wb::model
