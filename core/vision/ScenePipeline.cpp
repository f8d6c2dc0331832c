// SPDX-License-Identifier: Apache-2.0
#include "vision/ScenePipeline.hpp"

#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "vision/Camera.hpp"

namespace wb::vision {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

ScenePipeline::ScenePipeline(PipelineOptions opt) : opt_(opt), background_(opt.background) {}

void ScenePipeline::findTable(const cv::Mat& bgr) {
  cv::Mat& hsv = buf_.hsv;
  cv::Mat& colour = buf_.colour;
  cv::Mat& edges = buf_.canny;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::inRange(hsv, opt_.tableLow, opt_.tableHigh, colour);
  cv::Canny(colour, edges, opt_.cannyLow, opt_.cannyHigh);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(edges, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  tableRegion_.create(bgr.size(), CV_8UC1);
  tableRegion_.setTo(0);
  tableLines_.clear();
  if (contours.empty()) return;
  // Objects on the table break its colour into pieces: the hull of every piece is the table.
  std::vector<cv::Point> all;
  for (const auto& c : contours) all.insert(all.end(), c.begin(), c.end());
  std::vector<cv::Point> hull, poly;
  cv::convexHull(all, hull);
  cv::approxPolyDP(hull, poly, 3.0, true);
  cv::fillConvexPoly(tableRegion_, poly, cv::Scalar(255));
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const cv::Point a = poly[i], b = poly[(i + 1) % poly.size()];
    tableLines_.emplace_back(a.x, a.y, b.x, b.y);
  }
}

void ScenePipeline::setBackground(const cv::Mat& bgr, const cv::Mat& armMask) {
  background_.learn(bgr);
  bgArm_ = armMask.empty() ? cv::Mat::zeros(bgr.size(), CV_8UC1) : armMask.clone();
  findTable(bgr);
}

std::vector<Blob> ScenePipeline::process(const cv::Mat& bgr, const cv::Mat& armMask) {
  std::vector<Blob> out;
  times_ = {};
  auto t0 = Clock::now();
  findTable(bgr);
  times_.table = since(t0);
  if (!background_.ready() || background_.size() != bgr.size()) return out;  // no background of this size

  t0 = Clock::now();
  cv::Mat& ignore = buf_.ignore;
  bgArm_.copyTo(ignore);
  if (!armMask.empty()) cv::bitwise_or(ignore, armMask, ignore);
  times_.mask = since(t0);

  t0 = Clock::now();
  change_ = background_.apply(bgr);
  times_.edges = since(t0);

  t0 = Clock::now();
  cv::bitwise_and(change_, workspace_.empty() ? tableRegion_ : workspace_, change_);
  change_.setTo(0, ignore);
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(opt_.closeSize, opt_.closeSize));
  cv::morphologyEx(change_, change_, cv::MORPH_CLOSE, k);
  times_.difference = since(t0);

  t0 = Clock::now();
  // Outlines to areas: fill each outer contour.
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(change_, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::Mat& filled = buf_.filled;
  filled.create(change_.size(), CV_8UC1);
  filled.setTo(0);
  cv::drawContours(filled, contours, -1, cv::Scalar(255), cv::FILLED);
  filled.setTo(0, ignore);
  cv::Mat &labels = buf_.labels, &stats = buf_.stats, &centroids = buf_.centroids;
  const int n = cv::connectedComponentsWithStats(filled, labels, stats, centroids, 8, CV_32S);
  for (int i = 1; i < n; ++i) {
    const double area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < opt_.minArea) continue;
    Blob b;
    b.centroid = {centroids.at<double>(i, 0), centroids.at<double>(i, 1)};
    b.box = cv::Rect(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP), stats.at<int>(i, cv::CC_STAT_WIDTH),
                     stats.at<int>(i, cv::CC_STAT_HEIGHT));
    b.area = area;
    b.radius = std::sqrt(area / M_PI);
    cv::compare(labels, cv::Scalar(i), buf_.mine, cv::CMP_EQ);
    const cv::Scalar mean = cv::mean(bgr, buf_.mine);
    b.meanBgr = cv::Vec3d(mean[0], mean[1], mean[2]);
    out.push_back(b);
  }
  times_.blobs = since(t0);
  return out;
}

cv::Mat workspaceRegion(const Camera& c, const Eigen::Vector3d& centre, double hx, double hy, double height) {
  cv::Mat region = cv::Mat::zeros(c.height, c.width, CV_8UC1);
  std::vector<cv::Point> pts;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d X = centre + Eigen::Vector3d((k & 1) ? hx : -hx, (k & 2) ? hy : -hy, (k & 4) ? height : 0.0);
    Eigen::Vector2d px;
    if (c.project(X, px)) pts.emplace_back(cvRound(px.x()), cvRound(px.y()));
  }
  if (pts.size() < 3) return region;
  std::vector<cv::Point> hull;
  cv::convexHull(pts, hull);
  cv::fillConvexPoly(region, hull, cv::Scalar(255));
  return region;
}

}  // namespace wb::vision
