// SPDX-License-Identifier: Apache-2.0
#include "PoseText.hpp"

#include <cmath>

#include "math/Rotation.hpp"

namespace wb::widgets {

QString poseText(const math::Transform& T) {
  const Eigen::Vector3d rpy = math::rotationToRpy(T.R) * (180.0 / M_PI);
  auto f = [](double v) { return QString::number(std::abs(v) < 5e-4 ? 0.0 : v, 'f', 1); };
  return QStringLiteral("Tool  x %1  y %2  z %3 mm   roll %4  pitch %5  yaw %6 deg")
      .arg(f(T.p.x() * 1e3), f(T.p.y() * 1e3), f(T.p.z() * 1e3), f(rpy.x()), f(rpy.y()), f(rpy.z()));
}

}  // namespace wb::widgets
