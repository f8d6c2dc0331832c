// SPDX-License-Identifier: Apache-2.0
#include "vision/Operators.hpp"

#include <array>
#include <cmath>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

namespace wb::vision {

std::vector<cv::Point2f> harrisCorners(const cv::Mat& grey, int maxCorners, double quality, double minDistance) {
  std::vector<cv::Point2f> c;
  cv::goodFeaturesToTrack(grey, c, maxCorners, quality, minDistance, cv::noArray(), 3, true, 0.04);
  return c;
}

std::vector<cv::KeyPoint> fastCorners(const cv::Mat& grey, int threshold) {
  std::vector<cv::KeyPoint> k;
  cv::FAST(grey, k, threshold, true, cv::FastFeatureDetector::TYPE_9_16);
  return k;
}

namespace {
/// The 37 offsets of SUSAN's circular mask (radius 3.4 px): rows of 3, 5, 7, 7, 7, 5, 3.
const std::vector<cv::Point>& susanMask() {
  static const std::vector<cv::Point> mask = [] {
    std::vector<cv::Point> m;
    const int half[7] = {1, 2, 3, 3, 3, 2, 1};
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -half[dy + 3]; dx <= half[dy + 3]; ++dx) m.emplace_back(dx, dy);
    return m;
  }();
  return mask;
}
}  // namespace

std::vector<cv::Point2f> susanCorners(const cv::Mat& grey, const SusanOptions& opt) {
  CV_Assert(grey.type() == CV_8UC1);
  const auto& mask = susanMask();
  // Similarity by grey-level difference, as a table: c(d) = exp(-(d / t)^6).
  std::array<double, 511> sim{};
  for (int d = -255; d <= 255; ++d)
    sim[static_cast<std::size_t>(d + 255)] = std::exp(-std::pow(d / static_cast<double>(opt.brightness), 6));
  const double g = opt.geometric * static_cast<double>(mask.size());
  cv::Mat response = cv::Mat::zeros(grey.size(), CV_32F);
  for (int y = 3; y < grey.rows - 3; ++y)
    for (int x = 3; x < grey.cols - 3; ++x) {
      const int i0 = grey.at<uchar>(y, x);
      double n = 0, cx = 0, cy = 0;
      for (const auto& o : mask) {
        const double c = sim[static_cast<std::size_t>(grey.at<uchar>(y + o.y, x + o.x) - i0 + 255)];
        n += c;
        cx += c * o.x;
        cy += c * o.y;
      }
      if (n >= g) continue;
      // A corner's USAN lies to one side: its centroid is away from the nucleus.
      if (std::hypot(cx / n, cy / n) < opt.minCentroid) continue;
      response.at<float>(y, x) = static_cast<float>(g - n);
    }
  std::vector<cv::Point2f> out;
  for (int y = 3; y < grey.rows - 3; ++y)
    for (int x = 3; x < grey.cols - 3; ++x) {
      const float r = response.at<float>(y, x);
      if (r <= 0) continue;
      bool best = true;
      for (int dy = -2; dy <= 2 && best; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int yy = y + dy, xx = x + dx;
          if (yy < 0 || xx < 0 || yy >= grey.rows || xx >= grey.cols || (dx == 0 && dy == 0)) continue;
          const float o = response.at<float>(yy, xx);
          if (o > r || (o == r && (dy < 0 || (dy == 0 && dx < 0)))) {  // ties: the first in scan order wins
            best = false;
            break;
          }
        }
      if (best) out.emplace_back(static_cast<float>(x), static_cast<float>(y));
    }
  return out;
}

namespace {
cv::Mat gradientMagnitude(const cv::Mat& grey, bool scharr) {
  cv::Mat dx, dy, ax, ay, out;
  if (scharr) {
    cv::Scharr(grey, dx, CV_16S, 1, 0);
    cv::Scharr(grey, dy, CV_16S, 0, 1);
  } else {
    cv::Sobel(grey, dx, CV_16S, 1, 0, 3);
    cv::Sobel(grey, dy, CV_16S, 0, 1, 3);
  }
  const double norm = scharr ? 1.0 / 16 : 1.0 / 4;  // each kernel's weight per side
  cv::convertScaleAbs(dx, ax, norm);
  cv::convertScaleAbs(dy, ay, norm);
  cv::addWeighted(ax, 0.5, ay, 0.5, 0, out);
  return out;
}
}  // namespace

cv::Mat sobelEdges(const cv::Mat& grey) { return gradientMagnitude(grey, false); }
cv::Mat scharrEdgesGrey(const cv::Mat& grey) { return gradientMagnitude(grey, true); }

cv::Mat cannyEdges(const cv::Mat& grey, double low, double high) {
  cv::Mat e;
  cv::Canny(grey, e, low, high);
  return e;
}

cv::Mat laplacianOfGaussian(const cv::Mat& grey, double sigma) {
  cv::Mat f, blurred, lap;
  grey.convertTo(f, CV_32F);
  const int k = 2 * static_cast<int>(std::ceil(3 * sigma)) + 1;
  cv::GaussianBlur(f, blurred, cv::Size(k, k), sigma, sigma, cv::BORDER_REPLICATE);
  cv::Laplacian(blurred, lap, CV_32F, 1, 1.0, 0.0, cv::BORDER_REPLICATE);
  return lap * (sigma * sigma);
}

std::vector<cv::KeyPoint> logBlobs(const cv::Mat& grey, double sigma, double threshold) {
  const cv::Mat L = laplacianOfGaussian(grey, sigma);
  cv::Mat mx, mn;
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  cv::dilate(L, mx, k);
  cv::erode(L, mn, k);
  std::vector<cv::KeyPoint> out;
  for (int y = 1; y < L.rows - 1; ++y)
    for (int x = 1; x < L.cols - 1; ++x) {
      const float v = L.at<float>(y, x);
      if (std::abs(v) < threshold) continue;
      if ((v > 0 && v == mx.at<float>(y, x)) || (v < 0 && v == mn.at<float>(y, x)))
        out.emplace_back(cv::Point2f(static_cast<float>(x), static_cast<float>(y)),
                         static_cast<float>(2 * sigma * std::sqrt(2.0)), -1.f, std::abs(v));
    }
  return out;
}

std::vector<std::vector<cv::Point>> mserRegions(const cv::Mat& grey) {
  std::vector<std::vector<cv::Point>> regions;
  std::vector<cv::Rect> boxes;
  cv::MSER::create()->detectRegions(grey, regions, boxes);
  return regions;
}

std::vector<cv::KeyPoint> siftFeatures(const cv::Mat& grey, cv::Mat* descriptors) {
  std::vector<cv::KeyPoint> k;
  cv::Mat d;
  cv::SIFT::create()->detectAndCompute(grey, cv::noArray(), k, descriptors ? *descriptors : d);
  return k;
}

std::vector<float> hogDescriptor(const cv::Mat& grey) {
  const cv::HOGDescriptor hog(cv::Size(64, 128), cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9);
  cv::Mat window;
  if (grey.cols >= 64 && grey.rows >= 128) window = grey(cv::Rect((grey.cols - 64) / 2, (grey.rows - 128) / 2, 64, 128));
  else cv::resize(grey, window, cv::Size(64, 128));
  std::vector<float> d;
  hog.compute(window, d);
  return d;
}

}  // namespace wb::vision
