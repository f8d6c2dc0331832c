// SPDX-License-Identifier: Apache-2.0
// The largest sphere every silhouette holds: a sphere's discs in the rig's three cameras, one
// with its shadow on the floor joined to it, give back the sphere (a centroid of that view
// would not), two views are needed, and a view that does not hold the sphere shrinks it.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "vision/CameraFile.hpp"
#include "vision/SilhouetteSphere.hpp"

using namespace wb;

namespace {
/// The image of sphere (X, r) in camera c as a filled disc.
void disc(const vision::Camera& c, const Eigen::Vector3d& X, double r, cv::Mat& full) {
  full = cv::Mat::zeros(c.height, c.width, CV_8UC1);
  Eigen::Vector2d px;
  EXPECT_TRUE(c.project(X, px));
  const double rp = c.K(0, 0) * r / (c.R * X + c.t).z();
  cv::circle(full, cv::Point(cvRound(px.x()), cvRound(px.y())), cvRound(rp), cv::Scalar(255), cv::FILLED);
}

vision::SilhouetteView view(const vision::Camera& c, const cv::Mat& full) {
  const cv::Rect box = cv::boundingRect(full);
  return {&c, full(box).clone(), box};
}
}  // namespace

TEST(SilhouetteSphere, FindsTheSphereThatTheShadowedViewsCentroidMisses) {
  const auto rig = vision::defaultRig();
  const Eigen::Vector3d X(0.5, 0.1, 0.04);
  const double r = 0.04;
  std::vector<vision::SilhouetteView> views;
  double centroidError = 0;
  for (std::size_t c = 0; c < rig.size(); ++c) {
    cv::Mat full;
    disc(rig[c], X, r, full);
    if (c == 0) {  // its shadow: a floor patch beside it, joined to the disc
      std::vector<cv::Point> shadow;
      for (double a = 0; a < 2 * M_PI; a += 0.2) {
        Eigen::Vector2d px;
        ASSERT_TRUE(rig[c].project(Eigen::Vector3d(X.x() - 0.07 + 0.06 * std::cos(a), X.y() + 0.03 * std::sin(a), 0.0), px));
        shadow.emplace_back(cvRound(px.x()), cvRound(px.y()));
      }
      cv::fillConvexPoly(full, shadow, cv::Scalar(255));
      const cv::Moments m = cv::moments(full, true);
      Eigen::Vector2d truth;
      ASSERT_TRUE(rig[c].project(X, truth));
      centroidError = (Eigen::Vector2d(m.m10 / m.m00, m.m01 / m.m00) - truth).norm();
    }
    views.push_back(view(rig[c], full));
  }
  EXPECT_GT(centroidError, 4.0) << "the shadowed view's centroid is off by pixels";
  const auto s = vision::fitSphereToSilhouettes(views, X + Eigen::Vector3d(0.012, -0.01, 0.008), 0.08);
  ASSERT_TRUE(s);
  EXPECT_LT((s->centre - X).norm(), 0.004);
  EXPECT_NEAR(s->radius, r, 0.1 * r);
  // One view alone bounds nothing in depth.
  EXPECT_FALSE(vision::fitSphereToSilhouettes({views[0]}, X, 0.08));
  // A view that sees only half of it (its lower half cut) holds a smaller sphere only.
  cv::Mat cut = cv::Mat::zeros(rig[1].height, rig[1].width, CV_8UC1);
  views[1].mask.copyTo(cut(views[1].box));
  Eigen::Vector2d px;
  ASSERT_TRUE(rig[1].project(X, px));
  cut.rowRange(cvRound(px.y()), cut.rows).setTo(0);
  views[1] = view(rig[1], cut);
  const auto half = vision::fitSphereToSilhouettes(views, X, 0.08);
  ASSERT_TRUE(half);
  EXPECT_LT(half->radius, 0.75 * r);
}
