// SPDX-License-Identifier: Apache-2.0
#pragma once
// Cartesian obstacles: spheres in the base frame, kept clear of the arm's links. The arm is
// its stick figure (segments between consecutive joint-frame origins and on to the tool
// point) thickened by a link radius. Preallocated; update() and clearance() do not allocate.
#include <Eigen/Core>
#include <vector>

#include "kinematics/KinematicsWorkspace.hpp"
#include "model/RobotModel.hpp"

namespace wb::nmpc {

struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< m, base frame
  double radius = 0.05;                              ///< m
};

class ArmSegments {
 public:
  explicit ArmSegments(const model::RobotModel& m, double linkRadius = 0.03);
  /// Place the segments at configuration q.
  void update(const Eigen::VectorXd& q) noexcept;
  int count() const { return static_cast<int>(a_.size()); }
  double linkRadius() const { return linkRadius_; }
  /// Distance from the sphere's surface to segment i's surface (< 0: they overlap) [m].
  double clearance(const Sphere& s, int i) const noexcept;
  /// The smallest over all segments.
  double clearance(const Sphere& s) const noexcept;
  /// d clearance(s, i) / d q at the configuration of the last update() (n values): the
  /// segment's nearest point moved by the joints before it (zero when the sphere's centre is
  /// on the segment, where the distance has no direction).
  void clearanceGradient(const Sphere& s, int i, Eigen::Ref<Eigen::VectorXd> grad) const noexcept;

 private:
  const model::RobotModel& m_;
  kinematics::KinematicsWorkspace ws_;
  double linkRadius_;
  std::vector<Eigen::Vector3d> a_, b_;
};

}  // namespace wb::nmpc
