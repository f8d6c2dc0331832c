// SPDX-License-Identifier: Apache-2.0
#include "vision/Camera.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace wb::vision {

namespace {
Eigen::Vector2d distort(const Eigen::Matrix<double, 5, 1>& d, const Eigen::Vector2d& p) {
  const double x = p.x(), y = p.y(), r2 = x * x + y * y;
  const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  return {x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x), y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y};
}
}  // namespace

bool Camera::project(const Eigen::Vector3d& world, Eigen::Vector2d& px) const {
  const Eigen::Vector3d c = R * world + t;
  if (c.z() <= 1e-9) return false;
  const Eigen::Vector2d d = distort(dist, {c.x() / c.z(), c.y() / c.z()});
  px = {K(0, 0) * d.x() + K(0, 1) * d.y() + K(0, 2), K(1, 1) * d.y() + K(1, 2)};
  return true;
}

Eigen::Vector2d Camera::normalised(const Eigen::Vector2d& px) const {
  const double y = (px.y() - K(1, 2)) / K(1, 1);
  const double x = (px.x() - K(0, 2) - K(0, 1) * y) / K(0, 0);
  const Eigen::Vector2d target(x, y);
  Eigen::Vector2d p = target;
  // Fixed point p = target - (distort(p) - p); converges for the mild distortion of real lenses.
  for (int i = 0; i < 30; ++i) {
    Eigen::Vector2d next = target - (distort(dist, p) - p);
    if ((next - p).squaredNorm() < 1e-24) return next;
    p = next;
  }
  return p;
}

Ray Camera::ray(const Eigen::Vector2d& px) const {
  const Eigen::Vector2d n = normalised(px);
  Ray r;
  r.origin = centre();
  r.dir = (R.transpose() * Eigen::Vector3d(n.x(), n.y(), 1.0)).normalized();
  return r;
}

Camera Camera::lookAt(const std::string& name, const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                      const Eigen::Vector3d& up, double fovDeg, int width, int height) {
  Camera c;
  c.name = name;
  c.width = width;
  c.height = height;
  const Eigen::Vector3d z = (target - eye).normalized();  // optical axis
  const Eigen::Vector3d x = z.cross(up).normalized();     // image right
  const Eigen::Vector3d y = z.cross(x);                   // image down
  c.R.row(0) = x.transpose();
  c.R.row(1) = y.transpose();
  c.R.row(2) = z.transpose();
  c.t = -c.R * eye;
  const double f = 0.5 * width / std::tan(0.5 * fovDeg * M_PI / 180);
  c.K << f, 0, 0.5 * width, 0, f, 0.5 * height, 0, 0, 1;
  return c;
}

}  // namespace wb::vision
