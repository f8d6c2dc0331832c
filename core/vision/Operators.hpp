// SPDX-License-Identifier: Apache-2.0
#pragma once
// The image operators the thesis surveys (ch. 8), on 8-bit grey images, each timed by the
// vision benchmark: corners (Harris, FAST, SUSAN), edges (Sobel, Scharr, Canny), blobs
// (Laplacian of Gaussian at sigma = 1.4, MSER), descriptors (SIFT, HOG; SURF in Surf.hpp).
// SUSAN and SURF are not in Debian's OpenCV and are written here; the rest call OpenCV.
#include <opencv2/core.hpp>
#include <vector>

namespace wb::vision {

/// Harris corners: the strongest `maxCorners` with k = 0.04, at least `minDistance` px apart.
std::vector<cv::Point2f> harrisCorners(const cv::Mat& grey, int maxCorners = 200, double quality = 0.01, double minDistance = 5);
/// FAST-9 corners with non-maximum suppression.
std::vector<cv::KeyPoint> fastCorners(const cv::Mat& grey, int threshold = 20);

struct SusanOptions {
  int brightness = 27;       ///< t: grey levels within which a pixel counts as like the nucleus
  double geometric = 0.5;    ///< g as a share of the mask's 37 pixels (0.5 for corners)
  double minCentroid = 1.0;  ///< px: the USAN's centroid must lie this far from the nucleus
};
/// SUSAN corners (Smith and Brady 1997): the 37-pixel circular mask, the smooth similarity
/// exp(-((I - I0) / t)^6), response g - n where the USAN area n < g, the centroid test
/// against false corners on thin lines, and 5 x 5 non-maximum suppression.
std::vector<cv::Point2f> susanCorners(const cv::Mat& grey, const SusanOptions& opt = {});

/// Edge magnitudes, 8 bit: 0.5 |dx| + 0.5 |dy| of Sobel (3 x 3) or Scharr, and Canny's map.
cv::Mat sobelEdges(const cv::Mat& grey);
cv::Mat scharrEdgesGrey(const cv::Mat& grey);
cv::Mat cannyEdges(const cv::Mat& grey, double low = 50, double high = 150);

/// The scale-normalised Laplacian of Gaussian sigma^2 (Ixx + Iyy) (CV_32F).
cv::Mat laplacianOfGaussian(const cv::Mat& grey, double sigma = 1.4);
/// Blobs of radius ~ sigma sqrt 2: local extrema of the LoG whose |response| exceeds `threshold`.
std::vector<cv::KeyPoint> logBlobs(const cv::Mat& grey, double sigma = 1.4, double threshold = 8.0);
/// Maximally stable extremal regions (OpenCV's MSER, default parameters).
std::vector<std::vector<cv::Point>> mserRegions(const cv::Mat& grey);

/// SIFT keypoints and 128-d descriptors (OpenCV).
std::vector<cv::KeyPoint> siftFeatures(const cv::Mat& grey, cv::Mat* descriptors = nullptr);
/// HOG of a 64 x 128 window at the image's centre (9 bins, 8 x 8 cells, 16 x 16 blocks): 3780 values.
std::vector<float> hogDescriptor(const cv::Mat& grey);

}  // namespace wb::vision
