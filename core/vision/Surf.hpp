// SPDX-License-Identifier: Apache-2.0
#pragma once
// SURF (Bay, Tuytelaars and Van Gool, 2006), written here because Debian's OpenCV ships
// without its non-free module: an integral image; the determinant of box-filter Hessians
// det = Dxx Dyy - (0.9 Dxy)^2 over three octaves of four filter sizes (9, 15, 21, 27, then
// doubling); 3 x 3 x 3 non-maximum suppression with sub-sample refinement; the orientation
// from Haar wavelet responses in a sliding pi/3 window; the 64-d descriptor of sums of Haar
// responses (dx, dy, |dx|, |dy|) over 4 x 4 sub-regions of a 20 s window.
#include <opencv2/core.hpp>
#include <vector>

namespace wb::vision {

struct SurfOptions {
  double threshold = 0.0004;  ///< det of the Hessian on [0, 1] grey levels, normalised by filter area
  int octaves = 3;
  bool upright = false;  ///< U-SURF: skip the orientation
};

struct SurfResult {
  std::vector<cv::KeyPoint> keypoints;  ///< size = 2 x 1.2 L / 9 (diameter), angle in degrees
  cv::Mat descriptors;                  ///< CV_32F, one 64-d row per keypoint, unit length
};

class Surf {
 public:
  explicit Surf(SurfOptions opt = {});
  /// Keypoints and descriptors of an 8-bit grey image.
  SurfResult detectAndCompute(const cv::Mat& grey) const;
  /// Box sum over [x, x + w) x [y, y + h) of the integral image (clipped to the image).
  static double boxSum(const cv::Mat& integral, int x, int y, int w, int h);

 private:
  SurfOptions opt_;
};

/// How many keypoints of `a` reappear in `b`, image b = A(image a) for the 2 x 3 affine A:
/// keypoints of a that map inside b (and of b that map back inside a) are candidates; one
/// matches when a keypoint of b lies within `tolPx` of its image with a scale ratio within
/// a factor of 1.5. Repeatability = matches / min(candidates of a, candidates of b).
struct Repeatability {
  int candidatesA = 0, candidatesB = 0, matches = 0;
  double ratio = 0;
};
/// A textured grey test image for keypoint studies: a gradient with filled circles and
/// rectangles of random grey, blurred (sigma 1 px); deterministic for a seed.
cv::Mat texturedImage(cv::Size size, unsigned seed);

Repeatability repeatability(const std::vector<cv::KeyPoint>& a, const std::vector<cv::KeyPoint>& b, const cv::Mat& affine,
                            cv::Size sizeA, cv::Size sizeB, double tolPx = 2.5);

}  // namespace wb::vision
