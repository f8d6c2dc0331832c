// SPDX-License-Identifier: Apache-2.0
// The operator catalogue on images whose answer is known: a square's four corners (Harris,
// FAST, SUSAN; none on a straight edge for SUSAN), the edge filters' height on a step, the
// LoG's extremum on a dot, MSER's region, HOG's length; SURF's integral boxes against direct
// sums, its keypoint on a Gaussian blob at the blob's scale, and its repeatability and
// descriptor matching under rotation and scale, beside SIFT's on the same images.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "vision/Operators.hpp"
#include "vision/Surf.hpp"

using namespace wb::vision;

namespace {
cv::Mat square() {
  cv::Mat m(64, 64, CV_8UC1, cv::Scalar(30));
  cv::rectangle(m, cv::Rect(20, 20, 24, 24), cv::Scalar(220), cv::FILLED);
  // A lens never draws a perfect step; without blur FAST's scores tie and suppress each other.
  cv::GaussianBlur(m, m, cv::Size(0, 0), 0.8);
  return m;
}
const std::vector<cv::Point2f> kCorners{{20, 20}, {43, 20}, {20, 43}, {43, 43}};

/// Every true corner has a detection within `tol` px, and every detection is near a corner.
void expectSquareCorners(const std::vector<cv::Point2f>& got, double tol, const char* what) {
  for (const auto& c : kCorners) {
    double best = 1e9;
    for (const auto& p : got) best = std::min(best, static_cast<double>(std::hypot(p.x - c.x, p.y - c.y)));
    EXPECT_LT(best, tol) << what << " misses the corner at " << c;
  }
  for (const auto& p : got) {
    double best = 1e9;
    for (const auto& c : kCorners) best = std::min(best, static_cast<double>(std::hypot(p.x - c.x, p.y - c.y)));
    EXPECT_LT(best, tol + 1) << what << " has a false corner at " << p;
  }
}

cv::Mat texture(unsigned seed) { return texturedImage(cv::Size(320, 240), seed); }

cv::Mat rotateScale(const cv::Mat& src, double deg, double scale, cv::Mat& A) {
  A = cv::getRotationMatrix2D(cv::Point2f(src.cols / 2.f, src.rows / 2.f), deg, scale);
  cv::Mat out;
  cv::warpAffine(src, out, A, src.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

/// Nearest-neighbour descriptor matches (ratio test 0.8) that land within 3 px of the truth.
double correctMatchShare(const std::vector<cv::KeyPoint>& ka, const cv::Mat& da, const std::vector<cv::KeyPoint>& kb,
                         const cv::Mat& db, const cv::Mat& A, int* accepted) {
  int ok = 0, n = 0;
  for (int i = 0; i < da.rows; ++i) {
    double best = 1e9, second = 1e9;
    int bi = -1;
    for (int j = 0; j < db.rows; ++j) {
      const double d = cv::norm(da.row(i), db.row(j), cv::NORM_L2);
      if (d < best) {
        second = best;
        best = d;
        bi = j;
      } else if (d < second) {
        second = d;
      }
    }
    if (bi < 0 || best > 0.8 * second) continue;
    ++n;
    const cv::Point2f p = ka[static_cast<std::size_t>(i)].pt;
    const double x = A.at<double>(0, 0) * p.x + A.at<double>(0, 1) * p.y + A.at<double>(0, 2);
    const double y = A.at<double>(1, 0) * p.x + A.at<double>(1, 1) * p.y + A.at<double>(1, 2);
    if (std::hypot(kb[static_cast<std::size_t>(bi)].pt.x - x, kb[static_cast<std::size_t>(bi)].pt.y - y) < 3) ++ok;
  }
  *accepted = n;
  return n > 0 ? static_cast<double>(ok) / n : 0;
}
}  // namespace

TEST(Operators, CornerDetectorsFindTheSquaresFourCorners) {
  const cv::Mat m = square();
  expectSquareCorners(harrisCorners(m, 20, 0.05, 5), 2.0, "Harris");
  std::vector<cv::Point2f> fast;
  for (const auto& k : fastCorners(m, 40)) fast.push_back(k.pt);
  expectSquareCorners(fast, 2.0, "FAST");
  expectSquareCorners(susanCorners(m), 2.0, "SUSAN");
}

TEST(Operators, SusanSeesNoCornerOnAStraightEdgeOrFlatGround) {
  cv::Mat edge(64, 64, CV_8UC1, cv::Scalar(30));
  edge(cv::Rect(32, 0, 32, 64)).setTo(220);
  EXPECT_TRUE(susanCorners(edge).empty()) << "a straight edge has half the mask alike: n = g, no corner";
  EXPECT_TRUE(susanCorners(cv::Mat(64, 64, CV_8UC1, cv::Scalar(100))).empty());
}

TEST(Operators, EdgeFiltersMeasureAStepAndCannyMarksIt) {
  cv::Mat step(32, 32, CV_8UC1, cv::Scalar(50));
  step(cv::Rect(16, 0, 16, 32)).setTo(150);
  double mx = 0;
  cv::minMaxLoc(sobelEdges(step), nullptr, &mx);
  EXPECT_NEAR(mx, 50, 1) << "0.5 |dI/dx| of a 100-level step";
  cv::minMaxLoc(scharrEdgesGrey(step), nullptr, &mx);
  EXPECT_NEAR(mx, 50, 1);
  const cv::Mat c = cannyEdges(step);
  EXPECT_GT(cv::countNonZero(c.col(15)) + cv::countNonZero(c.col(16)), 28);
  EXPECT_EQ(cv::countNonZero(c.colRange(0, 10)), 0);
}

TEST(Operators, LaplacianOfGaussianPeaksOnADotAndMserFindsTheSquare) {
  cv::Mat dot(41, 41, CV_8UC1, cv::Scalar(20));
  cv::circle(dot, {20, 20}, 2, cv::Scalar(230), cv::FILLED);
  const auto blobs = logBlobs(dot, 1.4, 8.0);
  ASSERT_FALSE(blobs.empty());
  const auto strongest = *std::max_element(blobs.begin(), blobs.end(),
                                           [](const auto& a, const auto& b) { return a.response < b.response; });
  EXPECT_NEAR(strongest.pt.x, 20, 0.5);
  EXPECT_NEAR(strongest.pt.y, 20, 0.5);
  const cv::Mat L = laplacianOfGaussian(dot, 1.4);
  EXPECT_LT(L.at<float>(20, 20), 0) << "a bright dot: negative Laplacian at its centre";
  const auto regions = mserRegions(square());
  bool found = false;
  for (const auto& r : regions) found = found || (r.size() > 500 && r.size() < 700);  // the 24 x 24 square
  EXPECT_TRUE(found);
  EXPECT_EQ(hogDescriptor(texture(1)).size(), 3780u);
  EXPECT_GT(siftFeatures(texture(1)).size(), 30u);
}

TEST(Surf, BoxSumsEqualDirectSums) {
  const cv::Mat m = texture(3);
  cv::Mat f, ii;
  m.convertTo(f, CV_64F);
  cv::integral(f, ii, CV_64F);
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> x(-10, 330), y(-10, 250), w(1, 60);
  for (int k = 0; k < 200; ++k) {
    const int x0 = x(rng), y0 = y(rng), ww = w(rng), hh = w(rng);
    double direct = 0;
    for (int v = std::max(0, y0); v < std::min(m.rows, y0 + hh); ++v)
      for (int u = std::max(0, x0); u < std::min(m.cols, x0 + ww); ++u) direct += m.at<uchar>(v, u);
    EXPECT_NEAR(Surf::boxSum(ii, x0, y0, ww, hh), direct, 1e-6);
  }
}

TEST(Surf, FindsAGaussianBlobAtItsCentreAndScale) {
  for (double sigma : {3.0, 6.0}) {
    cv::Mat blob(128, 128, CV_8UC1);
    for (int v = 0; v < 128; ++v)
      for (int u = 0; u < 128; ++u)
        blob.at<uchar>(v, u) = static_cast<uchar>(
            40 + 180 * std::exp(-((u - 64.3) * (u - 64.3) + (v - 63.6) * (v - 63.6)) / (2 * sigma * sigma)));
    const auto r = Surf().detectAndCompute(blob);
    ASSERT_FALSE(r.keypoints.empty()) << sigma;
    const auto k = *std::max_element(r.keypoints.begin(), r.keypoints.end(),
                                     [](const auto& a, const auto& b) { return a.response < b.response; });
    EXPECT_NEAR(k.pt.x, 64.3, 1.0) << sigma;
    EXPECT_NEAR(k.pt.y, 63.6, 1.0) << sigma;
    // The box Hessian's scale s = 1.2 L / 9 peaks near the blob's sigma (scale-normalised det).
    EXPECT_GT(k.size / 2, 0.6 * sigma) << sigma;
    EXPECT_LT(k.size / 2, 1.6 * sigma) << sigma;
    EXPECT_NEAR(cv::norm(r.descriptors.row(0)), 1.0, 1e-5);
  }
}

TEST(Surf, RepeatableUnderRotationAndScaleBesideSift) {
  const cv::Mat img = texture(7);
  const Surf surf;
  const SurfResult a = surf.detectAndCompute(img);
  cv::Mat siftDa;
  const auto siftA = siftFeatures(img, &siftDa);
  ASSERT_GT(a.keypoints.size(), 30u);
  struct Case {
    double deg, scale;
  };
  for (const Case c : {Case{30, 1.0}, Case{0, 1.2}, Case{45, 1.2}}) {
    cv::Mat A;
    const cv::Mat warped = rotateScale(img, c.deg, c.scale, A);
    const SurfResult b = surf.detectAndCompute(warped);
    const Repeatability rs = repeatability(a.keypoints, b.keypoints, A, img.size(), warped.size());
    cv::Mat siftDb;
    const auto siftB = siftFeatures(warped, &siftDb);
    const Repeatability rsift = repeatability(siftA, siftB, A, img.size(), warped.size());
    int n = 0;
    const double share = correctMatchShare(a.keypoints, a.descriptors, b.keypoints, b.descriptors, A, &n);
    std::printf(
        "rotation %4.0f deg, scale %.1f: SURF repeatability %.2f (%d of %d), correct matches %.2f of %d; SIFT %.2f (%d of %d)\n",
        c.deg, c.scale, rs.ratio, rs.matches, std::min(rs.candidatesA, rs.candidatesB), share, n, rsift.ratio, rsift.matches,
        std::min(rsift.candidatesA, rsift.candidatesB));
    EXPECT_GT(rs.ratio, 0.4) << c.deg << " deg, x" << c.scale;
    EXPECT_GT(share, 0.6) << "descriptors match the same points";
    EXPECT_GT(n, 10);
  }
}
