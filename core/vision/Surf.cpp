// SPDX-License-Identifier: Apache-2.0
#include "vision/Surf.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace wb::vision {

Surf::Surf(SurfOptions opt) : opt_(opt) {}

double Surf::boxSum(const cv::Mat& ii, int x, int y, int w, int h) {
  const int W = ii.cols - 1, H = ii.rows - 1;
  const int x0 = std::clamp(x, 0, W), y0 = std::clamp(y, 0, H), x1 = std::clamp(x + w, 0, W), y1 = std::clamp(y + h, 0, H);
  if (x1 <= x0 || y1 <= y0) return 0;
  return ii.at<double>(y1, x1) - ii.at<double>(y0, x1) - ii.at<double>(y1, x0) + ii.at<double>(y0, x0);
}

namespace {

/// det of the box Hessian of size L (odd, multiple of 3) centred at pixel (x, y).
double hessianDet(const cv::Mat& ii, int x, int y, int L) {
  const int l = L / 3;
  const double area = static_cast<double>(L) * L;
  // Dyy: a (2l-1) x 3l column, middle third weighted -2 (total minus 3 x middle).
  const double dyy = Surf::boxSum(ii, x - l + 1, y - (3 * l - 1) / 2, 2 * l - 1, 3 * l) -
                     3 * Surf::boxSum(ii, x - l + 1, y - (l - 1) / 2, 2 * l - 1, l);
  const double dxx = Surf::boxSum(ii, x - (3 * l - 1) / 2, y - l + 1, 3 * l, 2 * l - 1) -
                     3 * Surf::boxSum(ii, x - (l - 1) / 2, y - l + 1, l, 2 * l - 1);
  const double dxy = Surf::boxSum(ii, x - l, y - l, l, l) + Surf::boxSum(ii, x + 1, y + 1, l, l) -
                     Surf::boxSum(ii, x + 1, y - l, l, l) - Surf::boxSum(ii, x - l, y + 1, l, l);
  const double xx = dxx / area, yy = dyy / area, xy = dxy / area;
  return xx * yy - 0.81 * xy * xy;
}

/// Haar wavelet responses of side `s` (even) centred at (x, y).
double haarX(const cv::Mat& ii, double x, double y, int s) {
  const int x0 = static_cast<int>(std::lround(x)) - s / 2, y0 = static_cast<int>(std::lround(y)) - s / 2;
  return Surf::boxSum(ii, x0 + s / 2, y0, s / 2, s) - Surf::boxSum(ii, x0, y0, s / 2, s);
}
double haarY(const cv::Mat& ii, double x, double y, int s) {
  const int x0 = static_cast<int>(std::lround(x)) - s / 2, y0 = static_cast<int>(std::lround(y)) - s / 2;
  return Surf::boxSum(ii, x0, y0 + s / 2, s, s / 2) - Surf::boxSum(ii, x0, y0, s, s / 2);
}

double gauss(double dx, double dy, double sigma) { return std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma)); }

/// Vertex of the parabola through (-1, a), (0, b), (1, c): an offset in [-1, 1].
double parabola(double a, double b, double c) {
  const double d = a - 2 * b + c;
  if (std::abs(d) < 1e-12) return 0;
  return std::clamp(0.5 * (a - c) / d, -1.0, 1.0);
}

}  // namespace

SurfResult Surf::detectAndCompute(const cv::Mat& grey) const {
  CV_Assert(grey.type() == CV_8UC1);
  cv::Mat f, ii;
  grey.convertTo(f, CV_64F, 1.0 / 255);
  cv::integral(f, ii, CV_64F);
  SurfResult res;
  struct Found {
    double x, y, L, response;
  };
  std::vector<Found> found;
  for (int o = 0; o < opt_.octaves; ++o) {
    const int step = 1 << o;
    int L[4];
    for (int i = 0; i < 4; ++i) L[i] = 3 * ((1 << (o + 1)) * (i + 1) + 1);
    const int cols = grey.cols / step, rows = grey.rows / step;
    std::vector<cv::Mat> maps(4);
    for (int i = 0; i < 4; ++i) {
      maps[static_cast<std::size_t>(i)] = cv::Mat::zeros(rows, cols, CV_64F);
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c)
          maps[static_cast<std::size_t>(i)].at<double>(r, c) = hessianDet(ii, c * step, r * step, L[i]);
    }
    for (int i = 1; i <= 2; ++i) {
      const int margin = (L[i + 1] / 2) / step + 1;  // the largest filter compared fits inside
      const cv::Mat &lo = maps[static_cast<std::size_t>(i - 1)], &mid = maps[static_cast<std::size_t>(i)],
                    &hi = maps[static_cast<std::size_t>(i + 1)];
      for (int r = margin; r < rows - margin; ++r)
        for (int c = margin; c < cols - margin; ++c) {
          const double v = mid.at<double>(r, c);
          if (v < opt_.threshold) continue;
          bool best = true;
          for (int dr = -1; dr <= 1 && best; ++dr)
            for (int dc = -1; dc <= 1 && best; ++dc) {
              if (lo.at<double>(r + dr, c + dc) >= v || hi.at<double>(r + dr, c + dc) >= v) best = false;
              if ((dr != 0 || dc != 0) && mid.at<double>(r + dr, c + dc) >= v) best = false;
            }
          if (!best) continue;
          // Sub-sample refinement, one parabola per axis.
          const double ox = parabola(mid.at<double>(r, c - 1), v, mid.at<double>(r, c + 1));
          const double oy = parabola(mid.at<double>(r - 1, c), v, mid.at<double>(r + 1, c));
          const double os = parabola(lo.at<double>(r, c), v, hi.at<double>(r, c));
          const double Ls = L[i] + os * (L[i + 1] - L[i]);  // sizes are evenly spaced in an octave
          found.push_back({(c + ox) * step, (r + oy) * step, Ls, v});
        }
    }
  }

  res.descriptors = cv::Mat(static_cast<int>(found.size()), 64, CV_32F);
  int row = 0;
  for (const auto& k : found) {
    const double s = 1.2 * k.L / 9.0;
    // Orientation: Haar responses (side 4 s) at grid points within 6 s, Gaussian 2 s.
    double angle = 0;
    if (!opt_.upright) {
      const int hs = std::max(2, 2 * static_cast<int>(std::lround(2 * s)));
      std::vector<std::array<double, 3>> resp;  // dx, dy, angle
      for (int i = -6; i <= 6; ++i)
        for (int j = -6; j <= 6; ++j) {
          if (i * i + j * j > 36) continue;
          const double px = k.x + i * s, py = k.y + j * s, w = gauss(i * s, j * s, 2 * s);
          const double dx = w * haarX(ii, px, py, hs), dy = w * haarY(ii, px, py, hs);
          resp.push_back({dx, dy, std::atan2(dy, dx)});
        }
      double bestNorm = -1;
      for (double a0 = -M_PI; a0 < M_PI; a0 += 0.15) {
        double sx = 0, sy = 0;
        for (const auto& r : resp) {
          double d = r[2] - a0;
          while (d < 0) d += 2 * M_PI;
          if (d < M_PI / 3) {
            sx += r[0];
            sy += r[1];
          }
        }
        if (sx * sx + sy * sy > bestNorm) {
          bestNorm = sx * sx + sy * sy;
          angle = std::atan2(sy, sx);
        }
      }
    }
    // Descriptor: 20 s window turned by the orientation, 4 x 4 sub-regions of 5 x 5 samples.
    const double ca = std::cos(angle), sa = std::sin(angle);
    const int hs = std::max(2, 2 * static_cast<int>(std::lround(s)));
    float* d = res.descriptors.ptr<float>(row);
    std::fill(d, d + 64, 0.f);
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j) {
        const double u = (i - 9.5) * s, v = (j - 9.5) * s;
        const double px = k.x + ca * u - sa * v, py = k.y + sa * u + ca * v;
        const double w = gauss(u, v, 3.3 * s);
        const double dx = haarX(ii, px, py, hs), dy = haarY(ii, px, py, hs);
        const double rx = w * (ca * dx + sa * dy), ry = w * (-sa * dx + ca * dy);
        float* cell = d + 4 * ((j / 5) * 4 + i / 5);
        cell[0] += static_cast<float>(rx);
        cell[1] += static_cast<float>(ry);
        cell[2] += static_cast<float>(std::abs(rx));
        cell[3] += static_cast<float>(std::abs(ry));
      }
    double n = 0;
    for (int q = 0; q < 64; ++q) n += static_cast<double>(d[q]) * d[q];
    n = std::sqrt(n);
    if (n > 0)
      for (int q = 0; q < 64; ++q) d[q] = static_cast<float>(d[q] / n);
    res.keypoints.emplace_back(cv::Point2f(static_cast<float>(k.x), static_cast<float>(k.y)), static_cast<float>(2 * s),
                               static_cast<float>(angle * 180 / M_PI), static_cast<float>(k.response));
    ++row;
  }
  return res;
}

cv::Mat texturedImage(cv::Size size, unsigned seed) {
  cv::RNG rng(seed == 0 ? 1 : seed);
  cv::Mat m(size, CV_8UC1);
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u) m.at<uchar>(v, u) = static_cast<uchar>(std::min(255, 60 + u / 8 + v / 8));
  const int area = size.width * size.height;
  for (int i = 0; i < 60 * area / 76800; ++i)
    cv::circle(m, {rng.uniform(0, size.width), rng.uniform(0, size.height)}, rng.uniform(3, 15), cv::Scalar(rng.uniform(0, 256)),
               cv::FILLED, cv::LINE_AA);
  for (int i = 0; i < 25 * area / 76800; ++i)
    cv::rectangle(
        m, cv::Rect(rng.uniform(0, size.width), rng.uniform(0, size.height), 2 * rng.uniform(3, 15), 2 * rng.uniform(3, 15)),
        cv::Scalar(rng.uniform(0, 256)), cv::FILLED);
  cv::GaussianBlur(m, m, cv::Size(0, 0), 1.0);
  return m;
}

Repeatability repeatability(const std::vector<cv::KeyPoint>& a, const std::vector<cv::KeyPoint>& b, const cv::Mat& affine,
                            cv::Size sizeA, cv::Size sizeB, double tolPx) {
  cv::Mat A;
  affine.convertTo(A, CV_64F);
  cv::Mat Ainv;
  cv::invertAffineTransform(A, Ainv);
  const double scale = std::sqrt(std::abs(cv::determinant(A.colRange(0, 2))));
  auto map = [](const cv::Mat& M, const cv::Point2f& p) {
    return cv::Point2d(M.at<double>(0, 0) * p.x + M.at<double>(0, 1) * p.y + M.at<double>(0, 2),
                       M.at<double>(1, 0) * p.x + M.at<double>(1, 1) * p.y + M.at<double>(1, 2));
  };
  const double margin = 10;
  auto inside = [margin](const cv::Point2d& p, cv::Size s) {
    return p.x >= margin && p.y >= margin && p.x < s.width - margin && p.y < s.height - margin;
  };
  Repeatability r;
  std::vector<const cv::KeyPoint*> inB;
  for (const auto& kb : b)
    if (inside(map(Ainv, kb.pt), sizeA)) inB.push_back(&kb);
  r.candidatesB = static_cast<int>(inB.size());
  for (const auto& ka : a) {
    const cv::Point2d p = map(A, ka.pt);
    if (!inside(p, sizeB)) continue;
    ++r.candidatesA;
    for (const cv::KeyPoint* kb : inB) {
      const double ratio = kb->size / (ka.size * scale);
      if (std::hypot(kb->pt.x - p.x, kb->pt.y - p.y) <= tolPx && ratio < 1.5 && ratio > 1 / 1.5) {
        ++r.matches;
        break;
      }
    }
  }
  const int n = std::min(r.candidatesA, r.candidatesB);
  r.ratio = n > 0 ? std::min(1.0, static_cast<double>(r.matches) / n) : 0;
  return r;
}

}  // namespace wb::vision
