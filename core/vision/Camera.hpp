// SPDX-License-Identifier: Apache-2.0
#pragma once
// A calibrated pinhole camera with OpenCV's distortion model (k1 k2 p1 p2 k3):
// x_cam = R x_world + t, (x, y) = x_cam / z, distorted, then u = fx x' + cx, v = fy y' + cy.
// Plain Eigen; the projection and its inverse are written here (OpenCV checks them in tests).
#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include "util/Error.hpp"

namespace wb::vision {

/// A viewing ray in world coordinates, dir of unit length.
struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(), dir = Eigen::Vector3d::UnitZ();
};

struct Camera {
  std::string name;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();                         ///< px
  Eigen::Matrix<double, 5, 1> dist = Eigen::Matrix<double, 5, 1>::Zero();  ///< k1 k2 p1 p2 k3
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();                         ///< world -> camera
  Eigen::Vector3d t = Eigen::Vector3d::Zero();                             ///< m
  int width = 320, height = 240;                                           ///< px

  Eigen::Vector3d centre() const { return -R.transpose() * t; }
  /// Pixel of a world point; false if it is not in front of the camera.
  bool project(const Eigen::Vector3d& world, Eigen::Vector2d& px) const;
  bool inImage(const Eigen::Vector2d& px) const { return px.x() >= 0 && px.y() >= 0 && px.x() < width && px.y() < height; }
  /// Undistorted normalised image coordinates (x/z, y/z) of a pixel (fixed-point inversion).
  Eigen::Vector2d normalised(const Eigen::Vector2d& px) const;
  /// The world ray through a pixel.
  Ray ray(const Eigen::Vector2d& px) const;

  /// A distortion-free camera at `eye` looking at `target` (up: the image's -v direction),
  /// horizontal field of view fovDeg.
  static Camera lookAt(const std::string& name, const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& up, double fovDeg, int width, int height);
};

/// A camera file that cannot be used: what() names the file, the field and the reason.
struct CameraFileError : Error {
  using Error::Error;
};

}  // namespace wb::vision
