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

ScenePipeline::ScenePipeline(PipelineOptions opt)
    : opt_(opt), background_(opt.background), square3_(cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3))),
      square5_(cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5))) {}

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
  cv::blur(bgr, backgroundF_, cv::Size(3, 3));  // smoothed, as the frame is: the ratio's noise down
  backgroundF_.convertTo(backgroundF_, CV_32FC3, 1.0, 1.0);
  // How far a channel's share may stray by noise alone: shadowNoise grey levels over what the
  // background has there (a green table's blue and red are dark, their shares noisy).
  cv::Mat channels[3];
  cv::split(backgroundF_, channels);
  for (int c = 0; c < 3; ++c) cv::divide(opt_.shadowNoise, channels[c], noiseShare_[c]);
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

  // The shading test: shadows, and the colour and brightness cue (what the edges miss: a
  // white ball's dark side, barely darker than a grey floor, has no strong outline).
  t0 = Clock::now();
  const bool shading = opt_.suppressShadows && backgroundF_.size() == bgr.size();
  if (shading) findShading(bgr);
  else shadow_.release();
  times_.shadows = since(t0);

  t0 = Clock::now();
  if (shading && opt_.colourCue) cv::bitwise_or(change_, buf_.recoloured, change_);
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
  if (shading && opt_.ownShade) {  // an object's shaded side joins its lit parts
    cv::bitwise_and(shadow_, workspace_.empty() ? tableRegion_ : workspace_, buf_.dev8);
    cv::bitwise_or(filled, buf_.dev8, filled);
  }
  filled.setTo(0, ignore);
  cv::Mat &labels = buf_.labels, &stats = buf_.stats, &centroids = buf_.centroids;
  const int n = cv::connectedComponentsWithStats(filled, labels, stats, centroids, 8, CV_32S);
  const cv::Rect frame(0, 0, bgr.cols, bgr.rows);
  // The tail of every blob: its colour and whether it is partial, over buf_.mine (what it is
  // measured on).
  const auto finish = [&](Blob& b) {
    b.radius = std::sqrt(b.area / M_PI);
    const cv::Scalar mean = cv::mean(bgr, buf_.mine);
    b.meanBgr = cv::Vec3d(mean[0], mean[1], mean[2]);
    // Partial: at the image border, or next to the arm (hidden behind it, or cut by its mask).
    b.partial = b.box.x <= 0 || b.box.y <= 0 || b.box.x + b.box.width >= bgr.cols || b.box.y + b.box.height >= bgr.rows;
    if (!b.partial && !ignore.empty()) {
      const cv::Rect near = (b.box + cv::Size(8, 8) - cv::Point(4, 4)) & frame;
      cv::dilate(buf_.mine(near), buf_.near, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(7, 7)));
      cv::bitwise_and(buf_.near, ignore(near), buf_.near);
      b.partial = cv::countNonZero(buf_.near) > 0;
    }
    out.push_back(b);
  };
  for (int i = 1; i < n; ++i) {
    const double area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < opt_.minArea) continue;
    Blob b;
    b.centroid = {centroids.at<double>(i, 0), centroids.at<double>(i, 1)};
    b.box = cv::Rect(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP), stats.at<int>(i, cv::CC_STAT_WIDTH),
                     stats.at<int>(i, cv::CC_STAT_HEIGHT));
    b.area = area;
    cv::compare(labels, cv::Scalar(i), buf_.mine, cv::CMP_EQ);
    b.silhouetteBox = b.box;
    b.silhouette = buf_.mine(b.box).clone();
    const cv::Rect old = b.box;
    cv::Mat roi = buf_.mine(old);  // a view: writing it edits buf_.mine
    bool cut = false;              // measured on part of the blob (buf_.litRoi)
    bool shaded = false;           // part of the blob is shadow-like (its shadow, or its own shade)
    if (!shadow_.empty()) {  // the object without its shadow, when enough of it is not shadow
      const double keep = std::max(opt_.minArea, opt_.shadowKeep * area);
      // An object whose colour differs from what it hides is its recoloured pixels: a shadow
      // only darkens. A grey or white one on a grey floor is what is not shadow (nor the
      // shadow's own outline).
      cv::bitwise_not(buf_.grey(old), buf_.litRoi);
      cv::bitwise_and(roi, buf_.litRoi, buf_.litRoi);
      cv::Moments mo = cv::moments(buf_.litRoi, true);
      if (mo.m00 < keep) {
        cv::bitwise_and(roi, buf_.object(old), buf_.litRoi);
        mo = cv::moments(buf_.litRoi, true);
      }
      shaded = mo.m00 < area;
      if (mo.m00 < area && mo.m00 >= keep) {
        b.centroid = {old.x + mo.m10 / mo.m00, old.y + mo.m01 / mo.m00};
        b.area = mo.m00;
        b.box = cv::boundingRect(buf_.litRoi) + old.tl();
        cut = true;
      }
    }
    if (cut) buf_.litRoi.copyTo(roi);
    // The balls in the blob: the circles through the outline of what is not shadow. Several:
    // balls touching in this view, one blob each. One, where part of the blob is shadow-like:
    // a sphere whose shaded side was taken for shadow is a crescent, and one whose colour
    // is the floor's where the floor shows behind it is recoloured only in part.
    if (opt_.outlineCircle) {
      if (shading) cv::bitwise_and(b.silhouette, buf_.object(old), buf_.fitRoi);
      else b.silhouette.copyTo(buf_.fitRoi);
      const auto& circles = cv::countNonZero(buf_.fitRoi) >= opt_.minArea
                                ? circle_.fit(buf_.fitRoi, b.silhouette, old, ignore, bgr.size())
                                : noCircles_;
      // A circle that is mostly shadow-like (darkened, uncoloured) is an untaken shadow, not
      // a ball; one too small to tell is no second ball.
      kept_.clear();
      bool shadowDropped = false;
      for (const auto& k : circles) {
        if (circles.size() >= 2 && k.radius < opt_.splitRadius) continue;
        if (shading && circles.size() >= 2 && shadowLike(k, old, b.silhouette) >= opt_.shadowLikeCircle) {
          shadowDropped = true;
          continue;
        }
        kept_.push_back(k);
      }
      if (kept_.size() >= 2 || (kept_.size() == 1 && (shaded || shadowDropped))) {
        roi.copyTo(buf_.measured);
        for (const auto& k : kept_) {
          Blob one = b;
          one.centroid = k.centre;
          one.area = M_PI * k.radius * k.radius;
          const int r = static_cast<int>(std::ceil(k.radius));
          one.box = cv::Rect(cvRound(k.centre.x()) - r, cvRound(k.centre.y()) - r, 2 * r + 1, 2 * r + 1) & old;
          one.outlineCircle = true;
          one.split = kept_.size() >= 2;
          // Measured on the pixels of the blob inside the circle.
          roi.setTo(0);
          cv::circle(roi, cv::Point(cvRound((k.centre.x() - old.x) * 16), cvRound((k.centre.y() - old.y) * 16)),
                     cvRound(k.radius * 16), cv::Scalar(255), cv::FILLED, cv::LINE_8, 4);
          cv::bitwise_and(roi, buf_.measured, roi);
          const int inside = cv::countNonZero(roi);
          if (inside == 0) {
            buf_.measured.copyTo(roi);
          } else if (kept_.size() >= 2) {
            // Its colour from what no other ball's circle covers: where two overlap in the
            // view, the nearer ball hides the other, and a mean over both is neither's.
            roi.copyTo(buf_.own);
            for (const auto& other : kept_)
              if (&other != &k)
                cv::circle(buf_.own, cv::Point(cvRound((other.centre.x() - old.x) * 16), cvRound((other.centre.y() - old.y) * 16)),
                           cvRound(other.radius * 16), cv::Scalar(0), cv::FILLED, cv::LINE_8, 4);
            if (cv::countNonZero(buf_.own) >= std::max(opt_.minArea, 0.25 * inside)) buf_.own.copyTo(roi);
          }
          finish(one);
        }
        continue;
      }
    }
    finish(b);
  }
  times_.blobs = since(t0);
  return out;
}

double ScenePipeline::shadowLike(const Circle& k, const cv::Rect& box, const cv::Mat& region) const {
  if (buf_.candidate.empty()) return 0.0;
  const int r = static_cast<int>(std::ceil(k.radius));
  int total = 0, dark = 0;
  for (int y = cvRound(k.centre.y()) - r; y <= cvRound(k.centre.y()) + r; ++y)
    for (int x = cvRound(k.centre.x()) - r; x <= cvRound(k.centre.x()) + r; ++x) {
      const int rx = x - box.x, ry = y - box.y;
      if (rx < 0 || ry < 0 || rx >= region.cols || ry >= region.rows || !region.at<unsigned char>(ry, rx)) continue;
      if ((x - k.centre.x()) * (x - k.centre.x()) + (y - k.centre.y()) * (y - k.centre.y()) > k.radius * k.radius) continue;
      ++total;
      dark += buf_.candidate.at<unsigned char>(y, x) ? 1 : 0;
    }
  return total > 0 ? static_cast<double>(dark) / total : 0.0;
}

namespace {
/// The share below which `fraction` of the histogram's count lies.
double quantile(const int* hist, int bins, double low, double high, double fraction) {
  long total = 0;
  for (int i = 0; i < bins; ++i) total += hist[i];
  long seen = 0;
  for (int i = 0; i < bins; ++i) {
    seen += hist[i];
    if (static_cast<double>(seen) >= fraction * static_cast<double>(total)) return low + (i + 0.5) * (high - low) / bins;
  }
  return high;
}
}  // namespace

void ScenePipeline::findShading(const cv::Mat& bgr) {
  Buffers& b = buf_;
  cv::blur(bgr, b.frameF, cv::Size(3, 3));
  b.frameF.convertTo(b.frameF, CV_32FC3, 1.0, 1.0);
  cv::divide(b.frameF, backgroundF_, b.ratio);
  cv::split(b.ratio, b.ch);
  cv::add(b.ch[0], b.ch[1], b.mean);
  cv::add(b.mean, b.ch[2], b.mean);
  // The exposure: most of the frame is the empty scene, so the median share is the camera's
  // gain against the background's. Shares are taken relative to it.
  constexpr int kGainBins = 256;
  constexpr double kGainLow = 0.0, kGainHigh = 6.0;  // the sum of three shares
  int gainHist[kGainBins] = {};
  for (int y = 0; y < b.mean.rows; y += 4) {
    const float* m = b.mean.ptr<float>(y);
    for (int x = 0; x < b.mean.cols; x += 4)
      ++gainHist[std::clamp(static_cast<int>((m[x] - kGainLow) / (kGainHigh - kGainLow) * kGainBins), 0, kGainBins - 1)];
  }
  const double gain = std::max(0.05, quantile(gainHist, kGainBins, kGainLow, kGainHigh, 0.5));
  b.mean.convertTo(b.mean, -1, 1.0 / gain);
  for (auto& c : b.ch) c.convertTo(c, -1, 3.0 / gain);  // each channel's share, relative to the gain
  // Grey: the same share in every channel. For a shadow, within what noise explains too: a
  // green table's blue and red are dark, their shares noisy (the colour cue keeps the strict
  // test, or a dark channel's change would go unseen).
  cv::absdiff(b.ch[0], b.mean, b.spread);
  cv::scaleAdd(noiseShare_[0], -3.0 / gain, b.spread, b.noisy);
  for (int c = 1; c < 3; ++c) {
    cv::absdiff(b.ch[c], b.mean, b.dev);
    cv::max(b.spread, b.dev, b.spread);
    cv::scaleAdd(noiseShare_[c], -3.0 / gain, b.dev, b.dev);
    cv::max(b.noisy, b.dev, b.noisy);
  }
  cv::addWeighted(b.mean, opt_.shadowSpread, b.spread, -1.0, 0.0, b.dev);
  cv::compare(b.dev, 0.0, b.grey, cv::CMP_GT);
  cv::addWeighted(b.mean, opt_.shadowSpread, b.noisy, -1.0, 0.0, b.dev);
  cv::compare(b.dev, 0.0, b.greyShadow, cv::CMP_GT);
  cv::inRange(b.mean, opt_.shadowLow, opt_.shadowHigh, shadow_);
  cv::bitwise_and(shadow_, b.greyShadow, shadow_);
  shadow_.copyTo(b.candidate);
  // One light: every cast shadow darkens by the same share. Take the most common share among
  // the candidates (none when too few agree) and keep only pixels near it, so that the shaded
  // side of a grey or white object (a smooth range of shares) is not taken for shadow.
  constexpr int kBins = 64;
  int hist[kBins] = {};
  int candidates = 0;
  for (int y = 0; y < shadow_.rows; ++y) {
    const unsigned char* s = shadow_.ptr<unsigned char>(y);
    const float* m = b.mean.ptr<float>(y);
    for (int x = 0; x < shadow_.cols; ++x)
      if (s[x]) {
        const int k = static_cast<int>((m[x] - opt_.shadowLow) / (opt_.shadowHigh - opt_.shadowLow) * kBins);
        ++hist[std::clamp(k, 0, kBins - 1)];
        ++candidates;
      }
  }
  double share = 0;
  int peak = -1;
  if (candidates >= opt_.minArea) {
    int smooth[kBins] = {};
    // Over +-shadowPeak of share: noise and the penumbra spread a small ball's shadow.
    const int w = static_cast<int>(std::lround(opt_.shadowPeak / ((opt_.shadowHigh - opt_.shadowLow) / kBins)));
    for (int i = 0; i < kBins; ++i)
      for (int k = std::max(0, i - w); k <= std::min(kBins - 1, i + w); ++k) smooth[i] += hist[k];
    peak = static_cast<int>(std::max_element(smooth, smooth + kBins) - smooth);
    if (smooth[peak] < opt_.minArea) peak = -1;  // scattered: no shadow, only noise and shading
  }
  if (peak < 0) {
    shadow_.setTo(0);
  } else {
    share = opt_.shadowLow + (peak + 0.5) * (opt_.shadowHigh - opt_.shadowLow) / kBins;
    cv::inRange(b.mean, share - opt_.shadowBand, share + opt_.shadowBand, b.lit);
    cv::bitwise_and(shadow_, b.lit, shadow_);
    // A cast shadow is a patch; a thin line at the shadow's share is the blurred outline of a
    // dark object crossing it, which the penumbra must not grow from.
    cv::morphologyEx(shadow_, shadow_, cv::MORPH_OPEN, square3_);
    // The penumbra: from the shadow's edge out to the lit floor the share rises from the
    // shadow's to 1, so the band misses a ring there. Grow the shadow into uncoloured pixels
    // next to it whose share is in that range, a pixel at a time.
    cv::inRange(b.mean, share - opt_.shadowBand, opt_.penumbraHigh, b.lit);
    cv::bitwise_and(b.lit, b.greyShadow, b.lit);
    for (int i = 0; i < opt_.penumbraWidth; ++i) {
      cv::dilate(shadow_, b.dev8, square3_);
      cv::bitwise_and(b.dev8, b.lit, shadow_);
    }
  }
  cv::bitwise_not(shadow_, b.notShadow);
  if (!opt_.colourCue) b.notShadow.copyTo(b.object);
  // The colour and brightness cue: recoloured, or brighter or darker than the exposure
  // explains, and not shadow.
  if (opt_.colourCue) {
    cv::inRange(b.mean, 1.0 - opt_.colourBand, 1.0 + opt_.colourBand, b.recoloured);
    cv::bitwise_and(b.recoloured, b.grey, b.recoloured);  // unchanged: same share, same colour
    // A shadow's outline: edges next to it where nothing else changed. No part of an object.
    cv::dilate(shadow_, b.shadowOutline, square5_);
    cv::bitwise_and(b.shadowOutline, b.recoloured, b.shadowOutline);
    cv::bitwise_and(b.shadowOutline, b.notShadow, b.shadowOutline);
    cv::bitwise_xor(b.notShadow, b.shadowOutline, b.object);  // the outline lies inside notShadow
    cv::bitwise_not(b.recoloured, b.recoloured);
    cv::bitwise_and(b.recoloured, b.notShadow, b.recoloured);
    if (share > 0) {  // where a shadow was and is not now (the arm moved): lit again, no colour
      cv::inRange(b.mean, 1.0 / (share + opt_.shadowBand), 1.0 / std::max(0.05, share - opt_.shadowBand), b.lit);
      cv::bitwise_and(b.lit, b.grey, b.lit);
      b.recoloured.setTo(0, b.lit);
    }
  }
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
