// SPDX-License-Identifier: Apache-2.0
#pragma once
// Camera files: OpenCV FileStorage (YAML or JSON) with camera_matrix (3x3),
// distortion_coefficients (4, 5 or more; the first five are used), rotation_matrix (3x3),
// translation_vector (3x1), image_width, image_height; x_cam = R x_world + t.
#include <string>
#include <vector>

#include "vision/Camera.hpp"

namespace wb::vision {

/// Throws CameraFileError naming the file, the field and the reason. The name is the file's stem.
Camera loadCamera(const std::string& path);
/// Throws CameraFileError if the file cannot be written.
void saveCamera(const Camera& c, const std::string& path);

/// The workbench's three-camera rig for the RV-2F cell (resources/cameras/): above, behind and
/// right of the workspace on perpendicular axes, 320 x 240, 60 deg horizontal field of view.
std::vector<Camera> defaultRig();
/// The rig's files in the resource directory, loaded.
std::vector<Camera> loadDefaultRig();

}  // namespace wb::vision
