// SPDX-License-Identifier: Apache-2.0
#pragma once
// Rotation helpers shared by kinematics, the CLI and the GUI.
// Roll-pitch-yaw follows the ZYX convention: R = Rz(yaw) * Ry(pitch) * Rx(roll).
#include <Eigen/Core>

namespace wb::math {

Eigen::Matrix3d rotX(double a);
Eigen::Matrix3d rotY(double a);
Eigen::Matrix3d rotZ(double a);
/// Rotation by angle about a unit axis (Rodrigues).
Eigen::Matrix3d axisAngle(const Eigen::Vector3d& unitAxis, double angle);
Eigen::Matrix3d rpyToRotation(const Eigen::Vector3d& rpy);
/// (roll, pitch, yaw) with pitch in [-pi/2, pi/2]; at pitch = +-pi/2 roll is set to 0.
Eigen::Vector3d rotationToRpy(const Eigen::Matrix3d& R);
Eigen::Matrix3d skew(const Eigen::Vector3d& v);
/// Rotation vector (axis * angle, angle in [0, pi]) of R: the matrix logarithm.
Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R);
/// E(rpy) with omega = E * d(rpy)/dt, for the ZYX roll-pitch-yaw convention.
Eigen::Matrix3d rpyRateToOmega(const Eigen::Vector3d& rpy);
/// Wrap an angle to (-pi, pi].
double wrapAngle(double a);

}  // namespace wb::math
