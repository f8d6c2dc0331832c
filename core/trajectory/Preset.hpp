// SPDX-License-Identifier: Apache-2.0
#pragma once
// Path descriptions as data: resources/presets/*.json (the thesis's examples per robot).
#include <memory>
#include <string>
#include <vector>

#include "trajectory/CartesianPath.hpp"
#include "trajectory/Knots.hpp"

namespace wb::trajectory {

/// Everything a path needs, SI units; fields a type does not use are ignored.
struct PathSpec {
  std::string type = "line";  ///< line, helix or ellipse
  Eigen::Vector3d start = Eigen::Vector3d::Zero(), end = Eigen::Vector3d::Zero(), centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d u = Eigen::Vector3d::UnitX(), v = Eigen::Vector3d::UnitY();
  double a = 0.1, b = 0.1, pitch = 0.0, duration = 1.0;
};

/// Throws std::invalid_argument naming the bad parameter.
std::shared_ptr<CartesianPath> makePath(const PathSpec& spec);

struct Preset {
  std::string name, robot, source, file;
  PathSpec path;
  int knots = 11;
  KnotPlacement placement = KnotPlacement::Time;
};

/// "helix" with robot "irp6" finds irp6-helix.json, then helix.json, in resources/presets
/// (and $WB_PRESET_PATH); a path to a file works too. Throws TrajectoryError naming the file,
/// the field and the reason.
Preset loadPreset(const std::string& nameOrPath, const std::string& robot);
std::vector<std::string> listPresets();

}  // namespace wb::trajectory
