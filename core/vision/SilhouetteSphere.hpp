// SPDX-License-Identifier: Apache-2.0
#pragma once
// The largest sphere consistent with every view's silhouette: each camera's blob (the whole
// changed region, shadow included) must hold the sphere's image. A shadow lies flat on the
// floor, where no sphere fits, and a view that segments only an object's lit side still
// holds it whole in its silhouette, so the sphere found is the object, not the blob's
// centroid pulled by its shadow or its shading. Found by a coarse-to-fine search around a
// starting point: at a point X, view v allows the radius d_v(X) z_v / f_v, where d_v is the
// distance [px] from X's image to the silhouette's outside; the sphere is the X with the
// largest smallest allowance.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "vision/Camera.hpp"

namespace wb::vision {

struct SilhouetteView {
  const Camera* camera = nullptr;
  cv::Mat mask;  ///< 8 bit, 255 inside the silhouette, over `box` of the camera's image
  cv::Rect box;  ///< px
};

struct FittedSphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< m
  double radius = 0;                                 ///< m
};

/// The sphere, searched from `start` on lattices of spacing reach / 3 and finer, each around
/// the best point so far (so within about 2 reach of start); nullopt with fewer than two
/// views or when no sphere fits.
std::optional<FittedSphere> fitSphereToSilhouettes(const std::vector<SilhouetteView>& views, const Eigen::Vector3d& start,
                                                   double reach);

}  // namespace wb::vision
