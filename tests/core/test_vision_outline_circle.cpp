// SPDX-License-Identifier: Apache-2.0
// The circles through a blob's outline: a sphere's lit crescent with a cast shadow's straight
// edge beside it gives back the sphere's disc (its centroid would not); the arm's edge and the
// image border are not outline; two balls in one blob give two circles; a straight-edged
// patch and too short an arc give none.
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
  const auto& cs = fit.fit(k.measured, k.region, k.box, {}, kFrame);
  ASSERT_EQ(cs.size(), 1u);
  const auto* c = &cs[0];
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
  const auto& c = fit.fit(k.measured, k.region, k.box, arm, kFrame);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_LT((c[0].centre - C).norm(), 0.6) << c[0].centre.transpose();

  // A ball cut by the image's top border: the border is not outline either.
  const Eigen::Vector2d D(100.2, 4.3);
  cv::Mat top = cv::Mat::zeros(kFrame, CV_8UC1);
  disc(top, D, r);
  cv::Mat topMeasured = top.clone();
  topMeasured.colRange(cvRound(D.x() + 0.5 * r), kFrame.width).setTo(0);
  const Case t = cut(topMeasured, top);
  const auto& d = fit.fit(t.measured, t.region, t.box, {}, kFrame);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_LT((d[0].centre - D).norm(), 0.8) << d[0].centre.transpose();
}

TEST(OutlineCircle, TwoBallsInOneBlobAreTwoCircles) {
  vision::OutlineCircle fit;
  // Two touching balls of different sizes, their lower parts taken for shade.
  const Eigen::Vector2d A(60.2, 50.1), B(78.4, 51.3);
  cv::Mat two = cv::Mat::zeros(kFrame, CV_8UC1);
  disc(two, A, 9.0);
  disc(two, B, 10.5);
  cv::Mat measured = two.clone();
  measured.rowRange(58, kFrame.height).setTo(0);
  Case k = cut(measured, two);
  const auto& cs = fit.fit(k.measured, k.region, k.box, {}, kFrame);
  ASSERT_EQ(cs.size(), 2u);
  const bool aFirst = (cs[0].centre - A).norm() < (cs[1].centre - A).norm();
  const auto& a = cs[aFirst ? 0 : 1];
  const auto& b = cs[aFirst ? 1 : 0];
  EXPECT_LT((a.centre - A).norm(), 1.0) << a.centre.transpose();
  EXPECT_LT((b.centre - B).norm(), 1.0) << b.centre.transpose();
  EXPECT_NEAR(a.radius, 9.0, 1.0);
  EXPECT_NEAR(b.radius, 10.5, 1.0);
  // One of them alone is one circle.
  cv::Mat one = cv::Mat::zeros(kFrame, CV_8UC1);
  disc(one, A, 9.0);
  cv::Mat oneMeasured = one.clone();
  oneMeasured.rowRange(58, kFrame.height).setTo(0);
  k = cut(oneMeasured, one);
  EXPECT_EQ(fit.fit(k.measured, k.region, k.box, {}, kFrame).size(), 1u) << "one ball";
}

TEST(OutlineCircle, AStraightPatchAndAShortArcGiveNone) {
  vision::OutlineCircle fit;
  Case k;
  // A shadow's straight-edged patch.
  cv::Mat patch = cv::Mat::zeros(kFrame, CV_8UC1);
  cv::rectangle(patch, cv::Point(30, 30), cv::Point(70, 45), cv::Scalar(255), cv::FILLED);
  cv::Mat patchMeasured = patch.clone();
  patchMeasured.colRange(50, kFrame.width).setTo(0);
  k = cut(patchMeasured, patch);
  EXPECT_TRUE(fit.fit(k.measured, k.region, k.box, {}, kFrame).empty()) << "a straight patch";

  // A ball of which only a thin cap (well under 120 degrees of its outline) borders the
  // background: the rest of its outline is inside a larger region.
  cv::Mat ball = cv::Mat::zeros(kFrame, CV_8UC1);
  disc(ball, {80.3, 60.2}, 10.0);
  cv::Mat big = ball.clone();
  cv::rectangle(big, cv::Point(60, 54), cv::Point(100, 80), cv::Scalar(255), cv::FILLED);
  k = cut(ball, big);
  EXPECT_TRUE(fit.fit(k.measured, k.region, k.box, {}, kFrame).empty()) << "a short arc";
}
