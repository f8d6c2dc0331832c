// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <QString>

#include "math/Transform.hpp"

namespace wb::widgets {

/// "x 450.0  y -150.1  z 431.8 mm  |  roll 0.0  pitch 0.0  yaw 0.0 deg": a pose as an operator reads it.
QString poseText(const math::Transform& T);

}  // namespace wb::widgets
