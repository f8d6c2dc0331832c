// SPDX-License-Identifier: Apache-2.0
#pragma once
// Cartesian tool paths with constant orientation (thesis ch. 3): position and its first two
// time derivatives, analytic.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace wb::trajectory {

class CartesianPath {
 public:
  virtual ~CartesianPath() = default;
  virtual std::string kind() const = 0;
  double duration() const { return duration_; }
  virtual Eigen::Vector3d position(double t) const = 0;
  virtual Eigen::Vector3d velocity(double t) const = 0;
  virtual Eigen::Vector3d acceleration(double t) const = 0;
  /// Curvature |x' x x''| / |x'|^3 [1/m] (0 where the path stands still).
  double curvature(double t) const;
  /// Notes the path made while being built (e.g. an orthonormalised ellipse basis).
  const std::vector<std::string>& warnings() const { return warnings_; }

 protected:
  explicit CartesianPath(double duration);
  double duration_;
  std::vector<std::string> warnings_;
};

/// x(t) = start + k t, k = (end - start) / T.
class LinePath : public CartesianPath {
 public:
  LinePath(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double duration);
  std::string kind() const override { return "line"; }
  Eigen::Vector3d position(double t) const override { return start_ + k_ * t; }
  Eigen::Vector3d velocity(double) const override { return k_; }
  Eigen::Vector3d acceleration(double) const override { return Eigen::Vector3d::Zero(); }

 private:
  Eigen::Vector3d start_, k_;
};

/// One turn in T: x(t) = centre + (a cos wt, b sin wt, c t / T), w = 2 pi / T; c is the pitch (rise per turn).
class HelixPath : public CartesianPath {
 public:
  HelixPath(const Eigen::Vector3d& centre, double a, double b, double pitch, double duration);
  std::string kind() const override { return "helix"; }
  Eigen::Vector3d position(double t) const override;
  Eigen::Vector3d velocity(double t) const override;
  Eigen::Vector3d acceleration(double t) const override;

 private:
  Eigen::Vector3d centre_;
  double a_, b_, c_, w_;
};

/// One turn in T: x(t) = X0 + a cos(wt) U + b sin(wt) V with U, V orthonormalised (Gram-Schmidt,
/// U first); a warning says so when the given U, V were not orthonormal.
class EllipsePath : public CartesianPath {
 public:
  EllipsePath(const Eigen::Vector3d& centre, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double a, double b,
              double duration);
  std::string kind() const override { return "ellipse"; }
  Eigen::Vector3d position(double t) const override;
  Eigen::Vector3d velocity(double t) const override;
  Eigen::Vector3d acceleration(double t) const override;
  const Eigen::Vector3d& u() const { return u_; }
  const Eigen::Vector3d& v() const { return v_; }

 private:
  Eigen::Vector3d centre_, u_, v_;
  double a_, b_, w_;
};

}  // namespace wb::trajectory
