// SPDX-License-Identifier: Apache-2.0
// The circle through a blob's outline: a sphere's lit crescent with a cast shadow's straight
// edge beside it gives back the sphere's disc (its centroid would not); the arm's edge and the
// image border are not outline; two balls in one blob, a straight-edged patch and too short
// an arc give no circle.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "vision/OutlineCircle.hpp"

using namespace wb;

namespace {
constexpr int kShift = 4;  // cv::circle's fixed point: centres to 1/16 px
void disc(cv::Mat& m, const Eigen::Vector2d& c, double r) {
  cv::circle(m, cv::Point(cvRound(c.x() * 16), cvRound(c.y() * 16)), cvRound(r * 16), cv::Scalar(255), cv::FILLED, cv::LINE_8,
             kShift);
}
struct Case {
  cv::Mat measured, region;
  cv::Rect box;
};
/// region and measured over the whole frame cut to region's bounding box.
Case cut(const cv::Mat& measured, const cv::Mat& region) {
  const cv::Rect box = cv::boundingRect(region);
  return {measured(box).clone(), region(box).clone(), box};
}
Eigen::Vector2d centroid(const cv::Mat& m) {
  const cv::Moments mo = cv::moments(m, true);
  return {mo.m10 / mo.m00, mo.m01 / mo.m00};
}
const cv::Size kFrame(160, 120);
}  // namespace

TEST(OutlineCircle, ACrescentBesideItsShadowGivesTheWholeDisc) {
  const Eigen::Vector2d C(70.3, 52.6);
  const double r = 11.2;
  cv::Mat region = cv::Mat::zeros(kFrame, CV_8UC1), ball = region.clone();
  disc(ball, C, r);
  // The shadow: a dark strip under the ball, wider than it, measured as object (its share
  // was not the shadow's), and the ball's lower 60 % taken for shadow (not measured).
  cv::Mat strip = cv::Mat::zeros(kFrame, CV_8UC1);
  cv::rectangle(strip, cv::Point(60, 60), cv::Point(92, 65), cv::Scalar(255), cv::FILLED);
  cv::bitwise_or(ball, strip, region);
  cv::Mat measured = ball.clone();
  measured.rowRange(cvRound(C.y() - 0.2 * r), kFrame.height).setTo(0);
  cv::bitwise_or(measured, strip, measured);
  const Case k = cut(measured, region);

  vision::OutlineCircle fit;
  const auto c = fit.fit(k.measured, k.region, k.box, {}, kFrame);
  ASSERT_TRUE(c.has_value());
  EXPECT_LT((c->centre - C).norm(), 0.6) << c->centre.transpose();
  EXPECT_NEAR(c->radius, r, 0.8);
  EXPECT_GT(c->span, 2.1);
  // What the fit is for: the measured part's centroid is well off the ball's centre.
  EXPECT_GT((centroid(measured) - C).norm(), 3.0);
}

TEST(OutlineCircle, TheArmsEdgeAndTheImageBorderAreNotOutline) {
  const Eigen::Vector2d C(40.4, 30.2);
  const double r = 9.0;
  cv::Mat ball = cv::Mat::zeros(kFrame, CV_8UC1);
  disc(ball, C, r);
  // The arm hides the ball's right fifth: the blob ends at the arm with a straight edge.
  cv::Mat arm = cv::Mat::zeros(kFrame, CV_8UC1);
  arm.colRange(cvRound(C.x() + 0.6 * r), kFrame.width).setTo(255);
  cv::Mat seen = ball.clone();
  seen.setTo(0, arm);
  // Measured: the top three quarters (the rest taken for shade).
  cv::Mat measured = seen.clone();
  measured.rowRange(cvRound(C.y() + 0.5 * r), kFrame.height).setTo(0);
  const Case k = cut(measured, seen);
  vision::OutlineCircle fit;
  const auto c = fit.fit(k.measured, k.region, k.box, arm, kFrame);
  ASSERT_TRUE(c.has_value());
  EXPECT_LT((c->centre - C).norm(), 0.6) << c->centre.transpose();

  // A ball cut by the image's top border: the border is not outline either.
  const Eigen::Vector2d D(100.2, 4.3);
  cv::Mat top = cv::Mat::zeros(kFrame, CV_8UC1);
  disc(top, D, r);
  cv::Mat topMeasured = top.clone();
  topMeasured.colRange(cvRound(D.x() + 0.5 * r), kFrame.width).setTo(0);
  const Case t = cut(topMeasured, top);
  const auto d = fit.fit(t.measured, t.region, t.box, {}, kFrame);
  ASSERT_TRUE(d.has_value());
  EXPECT_LT((d->centre - D).norm(), 0.8) << d->centre.transpose();
}

TEST(OutlineCircle, TwoBallsAStraightPatchAndAShortArcGiveNone) {
  vision::OutlineCircle fit;
  // Two touching balls in one blob: each holds a circle, so the blob is left whole.
  cv::Mat two = cv::Mat::zeros(kFrame, CV_8UC1);
  disc(two, {60.2, 50.1}, 9.0);
  disc(two, {76.7, 51.3}, 9.0);
  cv::Mat measured = two.clone();
  measured.rowRange(58, kFrame.height).setTo(0);
  Case k = cut(measured, two);
  EXPECT_FALSE(fit.fit(k.measured, k.region, k.box, {}, kFrame).has_value()) << "two balls";
  // With one of them it is found: the check is what says no above.
  cv::Mat one = cv::Mat::zeros(kFrame, CV_8UC1);
  disc(one, {60.2, 50.1}, 9.0);
  cv::Mat oneMeasured = one.clone();
  oneMeasured.rowRange(58, kFrame.height).setTo(0);
  k = cut(oneMeasured, one);
  EXPECT_TRUE(fit.fit(k.measured, k.region, k.box, {}, kFrame).has_value()) << "one ball";

  // A shadow's straight-edged patch.
  cv::Mat patch = cv::Mat::zeros(kFrame, CV_8UC1);
  cv::rectangle(patch, cv::Point(30, 30), cv::Point(70, 45), cv::Scalar(255), cv::FILLED);
  cv::Mat patchMeasured = patch.clone();
  patchMeasured.colRange(50, kFrame.width).setTo(0);
  k = cut(patchMeasured, patch);
  EXPECT_FALSE(fit.fit(k.measured, k.region, k.box, {}, kFrame).has_value()) << "a straight patch";

  // A ball of which only a thin cap (well under 120 degrees of its outline) borders the
  // background: the rest of its outline is inside a larger region.
  cv::Mat ball = cv::Mat::zeros(kFrame, CV_8UC1);
  disc(ball, {80.3, 60.2}, 10.0);
  cv::Mat big = ball.clone();
  cv::rectangle(big, cv::Point(60, 54), cv::Point(100, 80), cv::Scalar(255), cv::FILLED);
  k = cut(ball, big);
  EXPECT_FALSE(fit.fit(k.measured, k.region, k.box, {}, kFrame).has_value()) << "a short arc";
}
