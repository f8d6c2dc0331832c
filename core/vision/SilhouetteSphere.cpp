// SPDX-License-Identifier: Apache-2.0
#include "vision/SilhouetteSphere.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace wb::vision {

namespace {
struct Allowance {
  const Camera* camera;
  cv::Mat distance;  // px to the outside, over box grown by one pixel
  cv::Point origin;  // the distance image's top-left in the camera's image
};

/// The radius [m] view `a` allows a sphere centred at X (0 outside its silhouette).
double allows(const Allowance& a, const Eigen::Vector3d& X) {
  const Camera& c = *a.camera;
  const double z = (c.R * X + c.t).z();
  Eigen::Vector2d px;
  if (z <= 0 || !c.project(X, px)) return 0;
  const double u = px.x() - a.origin.x, v = px.y() - a.origin.y;
  if (u < 0 || v < 0 || u > a.distance.cols - 1.001 || v > a.distance.rows - 1.001) return 0;
  // Bilinear: the search steps finer than a pixel.
  const int x0 = static_cast<int>(u), y0 = static_cast<int>(v);
  const double fx = u - x0, fy = v - y0;
  const float* r0 = a.distance.ptr<float>(y0);
  const float* r1 = a.distance.ptr<float>(y0 + 1);
  const double d = (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
  return d * z / c.K(0, 0);
}
}  // namespace

std::optional<FittedSphere> fitSphereToSilhouettes(const std::vector<SilhouetteView>& views, const Eigen::Vector3d& start,
                                                   double reach) {
  std::vector<Allowance> as;
  for (const auto& v : views) {
    if (!v.camera || v.mask.empty() || v.mask.type() != CV_8UC1) continue;
    cv::Mat padded;
    cv::copyMakeBorder(v.mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    Allowance a{v.camera, {}, v.box.tl() - cv::Point(1, 1)};
    cv::distanceTransform(padded, a.distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    as.push_back(std::move(a));
  }
  if (as.size() < 2) return std::nullopt;
  auto score = [&](const Eigen::Vector3d& X) {
    double r = 1e9;
    for (const auto& a : as) r = std::min(r, allows(a, X));
    return r;
  };
  FittedSphere best{start, score(start)};
  // Coarse to fine: a 7 x 7 x 7 lattice around the best point, its spacing shrinking by half
  // each round, down to a fifth of a millimetre.
  for (double step = reach / 3; step > 2e-4; step *= 0.5) {
    const Eigen::Vector3d centre = best.centre;
    for (int i = -3; i <= 3; ++i)
      for (int j = -3; j <= 3; ++j)
        for (int k = -3; k <= 3; ++k) {
          const Eigen::Vector3d X = centre + step * Eigen::Vector3d(i, j, k);
          const double r = score(X);
          if (r > best.radius) best = {X, r};
        }
  }
  if (best.radius <= 0) return std::nullopt;
  return best;
}

}  // namespace wb::vision
