// SPDX-License-Identifier: Apache-2.0
#pragma once
// Round objects' circles in the image from the part of a blob's outline that borders the
// background. Where a sphere's shaded side is taken for shadow (a white ball lit from behind,
// a white ball on a white table) only a crescent of it is measured, and the crescent's
// centroid lies towards the light; the crescent's outer edge is still an arc of the sphere's
// outline, so a circle through that arc is the whole sphere. Two balls that touch are one
// blob whose outline holds two circles. A cast shadow's own edge, the arm and the image
// border are not outline and are left out; a RANSAC that scores a circle by its longest
// unbroken arc keeps a straight shadow edge from pulling it.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace wb::vision {

struct Circle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< px, in the frame
  double radius = 0;                                 ///< px
  int inliers = 0;                                   ///< outline points on its longest continuous arc
  double span = 0;                                   ///< rad: that arc
};

struct OutlineCircleOptions {
  double tolerance = 1.2;      ///< px: an outline point on the circle
  double minSpan = 2.1;        ///< rad (120 deg): the continuous arc that must be seen
  double secondSpan = 1.05;    ///< rad (60 deg): a second circle's arc that makes the blob two balls
  double maxGap = 3.0;         ///< px along the circle between an arc's neighbouring points
  int minInliers = 10;         ///< outline points on the circle
  double inside = 0.9;         ///< share of the disc that must lie in the blob's region
  int iterations = 64;         ///< RANSAC draws
  int maxCircles = 4;          ///< balls looked for in one region
};

class OutlineCircle {
 public:
  explicit OutlineCircle(OutlineCircleOptions opt = {}) : opt_(opt) {}
  /// measured: the pixels that are the object (255) over `box`; region: the blob's whole
  /// region there (the object, its shade and its shadow); ignore: the frame's occluders (the
  /// arm, 255), full size, may be empty; frame: the image's size. The circles the outline
  /// holds, the best first: none when it holds no circle the region contains; more than one
  /// when the region holds several balls (each further one on the outline beyond the ones
  /// before, with at least secondSpan of its arc there).
  const std::vector<Circle>& fit(const cv::Mat& measured, const cv::Mat& region, const cv::Rect& box,
                                 const cv::Mat& ignore, const cv::Size& frame);

 private:
  /// k's longest run of inliers with no gap over maxGap: k.inliers, k.span, and where it starts.
  void longestArc(const std::vector<Eigen::Vector2d>& pts, Circle& k, double& from);
  /// The disc of k lies in the region (or is hidden by the arm or the image border).
  bool holds(const cv::Mat& region, const cv::Rect& box, const Circle& k) const;
  /// The best circle of radius [smallest, the box's] through pts that passes the checks.
  std::optional<Circle> circleOf(const std::vector<Eigen::Vector2d>& pts, const cv::Mat& region, const cv::Rect& box,
                                 double smallest, double minSpan);

  OutlineCircleOptions opt_;
  // Kept between calls: no allocation once they have grown.
  std::vector<std::vector<cv::Point>> contours_;
  std::vector<Eigen::Vector2d> points_, rest_;
  std::vector<Circle> circles_;
  std::vector<double> angles_;
  const cv::Mat* ignore_ = nullptr;  // this call's occluders and frame size
  cv::Size frame_;
};

}  // namespace wb::vision
