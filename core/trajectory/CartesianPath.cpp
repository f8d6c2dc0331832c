// SPDX-License-Identifier: Apache-2.0
#include "trajectory/CartesianPath.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace wb::trajectory {

CartesianPath::CartesianPath(double duration) : duration_(duration) {
  if (!(duration > 0) || !std::isfinite(duration))
    throw std::invalid_argument("duration must be a positive number of seconds (got " + std::to_string(duration) + ")");
}

double CartesianPath::curvature(double t) const {
  const Eigen::Vector3d v = velocity(t), a = acceleration(t);
  const double s = v.norm();
  return s < 1e-12 ? 0.0 : v.cross(a).norm() / (s * s * s);
}

LinePath::LinePath(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double duration)
    : CartesianPath(duration), start_(start), k_((end - start) / duration) {
  if ((end - start).norm() < 1e-9) throw std::invalid_argument("line: start and end are the same point");
}

HelixPath::HelixPath(const Eigen::Vector3d& centre, double a, double b, double pitch, double duration)
    : CartesianPath(duration), centre_(centre), a_(a), b_(b), c_(pitch), w_(2 * M_PI / duration) {
  if (!(a > 0) || !(b > 0))
    throw std::invalid_argument("helix: radii a and b must be positive (got " + std::to_string(a) + ", " + std::to_string(b) +
                                ")");
}
Eigen::Vector3d HelixPath::position(double t) const {
  return centre_ + Eigen::Vector3d(a_ * std::cos(w_ * t), b_ * std::sin(w_ * t), c_ * t / duration_);
}
Eigen::Vector3d HelixPath::velocity(double t) const {
  return {-a_ * w_ * std::sin(w_ * t), b_ * w_ * std::cos(w_ * t), c_ / duration_};
}
Eigen::Vector3d HelixPath::acceleration(double t) const {
  return {-a_ * w_ * w_ * std::cos(w_ * t), -b_ * w_ * w_ * std::sin(w_ * t), 0.0};
}

EllipsePath::EllipsePath(const Eigen::Vector3d& centre, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double a, double b,
                         double duration)
    : CartesianPath(duration), centre_(centre), a_(a), b_(b), w_(2 * M_PI / duration) {
  if (!(a > 0) || !(b > 0)) throw std::invalid_argument("ellipse: semi-axes a and b must be positive");
  if (u.norm() < 1e-12 || v.norm() < 1e-12) throw std::invalid_argument("ellipse: U and V must be non-zero");
  u_ = u.normalized();
  Eigen::Vector3d vv = v - u_.dot(v) * u_;
  if (vv.norm() < 1e-9 * v.norm()) throw std::invalid_argument("ellipse: U and V are parallel");
  v_ = vv.normalized();
  std::ostringstream os;
  os.precision(4);
  if (std::abs(u.norm() - 1) > 1e-9) os << "U has length " << u.norm() << "; ";
  if (std::abs(v.norm() - 1) > 1e-9) os << "V has length " << v.norm() << "; ";
  const double cosAngle = u.normalized().dot(v.normalized());
  if (std::abs(cosAngle) > 1e-9) os << "U and V are at " << std::acos(cosAngle) * 180 / M_PI << " deg, not 90; ";
  if (!os.str().empty())
    warnings_.push_back("ellipse: " + os.str() + "orthonormalised by Gram-Schmidt (U first) to U = [" + std::to_string(u_.x()) +
                        ", " + std::to_string(u_.y()) + ", " + std::to_string(u_.z()) + "], V = [" + std::to_string(v_.x()) +
                        ", " + std::to_string(v_.y()) + ", " + std::to_string(v_.z()) + "]");
}
Eigen::Vector3d EllipsePath::position(double t) const {
  return centre_ + a_ * std::cos(w_ * t) * u_ + b_ * std::sin(w_ * t) * v_;
}
Eigen::Vector3d EllipsePath::velocity(double t) const { return w_ * (-a_ * std::sin(w_ * t) * u_ + b_ * std::cos(w_ * t) * v_); }
Eigen::Vector3d EllipsePath::acceleration(double t) const {
  return -w_ * w_ * (a_ * std::cos(w_ * t) * u_ + b_ * std::sin(w_ * t) * v_);
}

}  // namespace wb::trajectory
