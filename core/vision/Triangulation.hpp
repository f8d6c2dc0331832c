// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where the cameras' rays meet. The thesis's rule: with two cameras, the midpoint of the
// shortest segment between the two viewing rays; with three, the centroid of the three
// pairwise midpoints; with n, all C(n, 2) pairs. Also the linear least-squares (DLT)
// estimate on the undistorted coordinates. Both are reported with their residuals.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "vision/Camera.hpp"

namespace wb::vision {

struct Midpoint {
  Eigen::Vector3d point;  ///< m
  double gap = 0;         ///< length of the shortest segment between the rays [m]
};
/// nullopt for (near-)parallel rays.
std::optional<Midpoint> midpoint(const Ray& a, const Ray& b);

/// One camera's view of the point: the camera and the pixel.
struct Observation {
  const Camera* camera = nullptr;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};

struct Triangulation {
  Eigen::Vector3d midpoint = Eigen::Vector3d::Zero();  ///< centroid of the pairwise midpoints [m]
  double largestGap = 0;                               ///< the largest pair's shortest-segment length [m]
  int pairs = 0;                                       ///< pairs that were not parallel
  Eigen::Vector3d dlt = Eigen::Vector3d::Zero();       ///< least-squares estimate [m]
  double midpointReprojection = 0;                     ///< RMS pixel error of `midpoint` over the cameras [px]
  double dltReprojection = 0;                          ///< the same for `dlt` [px]
};

/// nullopt with fewer than two observations or when every pair is parallel.
std::optional<Triangulation> triangulate(const std::vector<Observation>& views);

}  // namespace wb::vision
