// SPDX-License-Identifier: Apache-2.0
#pragma once
// A scene file for the synthetic cameras: the robot and its pose, coloured spheres and boxes
// in the cell, the sensor's noise and gain and the noise's seed. JSON:
//   {"robot": "rv2f", "q": [rad...], "noise": grey levels, "gain": factor, "seed": n,
//    "spheres": [{"centre": [x, y, z] m, "radius": m, "colour": [b, g, r]}],
//    "boxes": [{"centre": [x, y, z] m, "half_size": [hx, hy, hz] m, "colour": [b, g, r]}],
//    "light": [x, y, z] towards the light (lit cell: shading and shadows), "ambient": 0..1,
//    "shadows": bool, "table": bool, "table_colour": [b, g, r], "table_texture": grey levels, "blur": px,
//    "gain_drift": 0..0.5}
// Every key is optional. A bad file throws SceneFileError naming the file, the JSON path and
// the reason.
#include <string>
#include <vector>

#include "util/Error.hpp"
#include "vision/SyntheticScene.hpp"

namespace wb::vision {

struct SceneFileError : Error {
  using Error::Error;
};

struct SceneFile {
  std::string robot = "rv2f";
  std::vector<double> q;  ///< rad or m; empty: the robot's ready pose
  std::vector<SceneSphere> spheres;
  std::vector<SceneBox> boxes;
  double noise = 2.0, gain = 1.0;
  unsigned seed = 1;
  Lighting lighting;  ///< enabled by "light"
  bool table = true;
  cv::Scalar tableColour = SceneOptions().tableColour;
  double blur = 0, gainDrift = 0, tableTexture = 0;
  /// The rendering options this file asks for.
  SceneOptions options() const;
};

[[nodiscard]] SceneFile loadSceneFile(const std::string& path);
/// The same from text (`name` is the file named in errors).
[[nodiscard]] SceneFile parseSceneFile(const std::string& text, const std::string& name);

}  // namespace wb::vision
