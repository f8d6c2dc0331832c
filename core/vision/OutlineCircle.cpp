// SPDX-License-Identifier: Apache-2.0
#include "vision/OutlineCircle.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>

namespace wb::vision {

namespace {

/// The circle through three points; none when they are (nearly) on a line.
std::optional<Circle> through(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d ab = b - a, ac = c - a;
  const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  if (std::abs(d) < 1e-6 * std::max(1.0, ab.squaredNorm() * ac.squaredNorm())) return std::nullopt;
  const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
  const Eigen::Vector2d o((ac.y() * ab2 - ab.y() * ac2) / d, (ab.x() * ac2 - ac.x() * ab2) / d);
  Circle k;
  k.centre = a + o;
  k.radius = o.norm();
  return k;
}

/// Pixel (x, y) of a blob's region mask is set (none outside the mask).
bool inRegion(const cv::Mat& region, int x, int y) {
  return x >= 0 && y >= 0 && x < region.cols && y < region.rows && region.at<unsigned char>(y, x) != 0;
}

/// p within tol of circle k; p's angle about k's centre; angle a on the arc [from, from + span].
bool near(const Eigen::Vector2d& p, const Circle& k, double tol) { return std::abs((p - k.centre).norm() - k.radius) <= tol; }
double angleOf(const Eigen::Vector2d& p, const Circle& k) { return std::atan2(p.y() - k.centre.y(), p.x() - k.centre.x()); }
bool inArc(double a, double from, double span) {
  double d = a - from;
  while (d < 0) d += 2 * M_PI;
  while (d >= 2 * M_PI) d -= 2 * M_PI;
  return d <= span;
}

/// Least squares circle (distance to the circle) over the points within tol of k on its arc.
void refine(const std::vector<Eigen::Vector2d>& pts, double tol, double from, double span, Circle& k) {
  for (int it = 0; it < 5; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jtr = Eigen::Vector3d::Zero();
    int n = 0;
    for (const auto& p : pts) {
      const Eigen::Vector2d d = p - k.centre;
      const double dist = d.norm();
      if (dist < 1e-9 || std::abs(dist - k.radius) > tol || !inArc(angleOf(p, k), from, span)) continue;
      const Eigen::Vector3d J(-d.x() / dist, -d.y() / dist, -1.0);
      JtJ += J * J.transpose();
      Jtr += J * (dist - k.radius);
      ++n;
    }
    if (n < 3) return;
    const Eigen::Vector3d step = JtJ.ldlt().solve(-Jtr);
    if (!step.allFinite()) return;
    k.centre += step.head<2>();
    k.radius += step.z();
    if (step.norm() < 1e-3) return;
  }
}

}  // namespace

const std::vector<Circle>& OutlineCircle::fit(const cv::Mat& measured, const cv::Mat& region, const cv::Rect& box,
                                              const cv::Mat& ignore, const cv::Size& frame) {
  circles_.clear();
  // The outline: the measured part's edge where the region ends (not where it meets its own
  // shade or shadow), away from the arm and the image border.
  ignore_ = &ignore;
  frame_ = frame;
  cv::findContours(measured, contours_, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  points_.clear();
  for (const auto& c : contours_)
    for (const auto& p : c) {
      const int fx = p.x + box.x, fy = p.y + box.y;
      if (fx <= 0 || fy <= 0 || fx >= frame.width - 1 || fy >= frame.height - 1) continue;
      bool edge = false;
      for (int dy = -1; dy <= 1 && !edge; ++dy)
        for (int dx = -1; dx <= 1 && !edge; ++dx) edge = !inRegion(region, p.x + dx, p.y + dy);
      if (!edge) continue;
      bool occluded = false;
      if (!ignore.empty())
        for (int dy = -2; dy <= 2 && !occluded; ++dy)
          for (int dx = -2; dx <= 2 && !occluded; ++dx) {
            const int x = fx + dx, y = fy + dy;
            occluded = x >= 0 && y >= 0 && x < ignore.cols && y < ignore.rows && ignore.at<unsigned char>(y, x) != 0;
          }
      if (!occluded) points_.emplace_back(fx, fy);
    }
  const auto first = circleOf(points_, region, box, 2.0, opt_.minSpan);
  if (!first) return circles_;
  circles_.push_back(*first);
  // More balls in one blob: the outline beyond the circles found holds another one.
  while (static_cast<int>(circles_.size()) < opt_.maxCircles) {
    rest_.clear();
    for (const auto& p : points_) {
      bool beyond = true;
      for (const auto& c : circles_) beyond = beyond && (p - c.centre).norm() > c.radius + opt_.tolerance;
      if (beyond) rest_.push_back(p);
    }
    const auto next = circleOf(rest_, region, box, std::max(3.0, 0.5 * first->radius), opt_.secondSpan);
    if (!next) break;
    circles_.push_back(*next);
  }
  return circles_;
}

void OutlineCircle::longestArc(const std::vector<Eigen::Vector2d>& pts, Circle& k, double& from) {
  // An outline is continuous: the inliers of a true circle follow each other along its arc,
  // where a straight edge touches a circle only at a few separate places.
  angles_.clear();
  for (const auto& p : pts)
    if (near(p, k, opt_.tolerance)) angles_.push_back(angleOf(p, k));
  k.inliers = 0;
  k.span = 0;
  from = 0;
  const int n = static_cast<int>(angles_.size());
  if (n < 2) return;
  std::sort(angles_.begin(), angles_.end());
  const double step = opt_.maxGap / std::max(k.radius, 1.0);
  // Start each run after a gap (or anywhere, when there is none), and follow it round.
  int start = -1;
  for (int i = 0; i < n; ++i) {
    const double gap = i == 0 ? angles_[0] + 2 * M_PI - angles_[n - 1] : angles_[i] - angles_[i - 1];
    if (gap > step) {
      start = i;
      break;
    }
  }
  if (start < 0) {  // the whole turn
    k.inliers = n;
    k.span = 2 * M_PI;
    from = angles_[0];
    return;
  }
  for (int i = start; i < start + n;) {
    int j = i, count = 1;
    double span = 0;
    while (j + 1 < start + n) {
      const double a0 = angles_[j % n], a1 = angles_[(j + 1) % n];
      const double gap = a1 >= a0 ? a1 - a0 : a1 + 2 * M_PI - a0;
      if (gap > step) break;
      span += gap;
      ++j;
      ++count;
    }
    if (count > k.inliers) {
      k.inliers = count;
      k.span = span;
      from = angles_[i % n];
    }
    i = j + 1;
  }
}

bool OutlineCircle::holds(const cv::Mat& region, const cv::Rect& box, const Circle& k) const {
  // The disc must be the blob's: inside its region (a pixel's slack for the outline), or
  // hidden (behind the arm, beyond the image border).
  const int r = static_cast<int>(std::ceil(k.radius));
  const double cx = k.centre.x() - box.x, cy = k.centre.y() - box.y;
  int total = 0, inside = 0;
  for (int y = cvRound(cy) - r; y <= cvRound(cy) + r; ++y)
    for (int x = cvRound(cx) - r; x <= cvRound(cx) + r; ++x) {
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > k.radius * k.radius) continue;
      ++total;
      const int fx = x + box.x, fy = y + box.y;
      bool in = fx < 0 || fy < 0 || fx >= frame_.width || fy >= frame_.height ||
                (!ignore_->empty() && ignore_->at<unsigned char>(fy, fx) != 0);
      for (int ky = -1; ky <= 1 && !in; ++ky)
        for (int kx = -1; kx <= 1 && !in; ++kx) in = inRegion(region, x + kx, y + ky);
      inside += in ? 1 : 0;
    }
  return total > 0 && inside >= opt_.inside * total;
}

std::optional<Circle> OutlineCircle::circleOf(const std::vector<Eigen::Vector2d>& pts, const cv::Mat& region,
                                              const cv::Rect& box, double smallest, double minSpan) {
  const int n = static_cast<int>(pts.size());
  if (n < opt_.minInliers) return std::nullopt;
  // A circle larger than the region could hold is a straight edge's.
  const double largest = 0.5 * std::max(box.width, box.height) + opt_.tolerance;
  std::uint32_t state = 0x9E3779B9u ^ static_cast<std::uint32_t>(n);  // the same draws for the same blob
  const auto draw = [&]() {
    state = state * 1664525u + 1013904223u;
    return static_cast<int>((state >> 8) % static_cast<std::uint32_t>(n));
  };
  std::optional<Circle> best;
  double bestFrom = 0;
  for (int it = 0; it < opt_.iterations; ++it) {
    const int i = draw(), j = draw(), k = draw();
    if (i == j || j == k || i == k) continue;
    auto c = through(pts[i], pts[j], pts[k]);
    if (!c || c->radius > largest || c->radius < smallest) continue;
    if (best) {  // the longest arc holds at most all the inliers: skip a circle that cannot win
      int in = 0;
      for (const auto& p : pts) in += near(p, *c, opt_.tolerance) ? 1 : 0;
      if (in <= best->inliers) continue;
    }
    double from = 0;
    longestArc(pts, *c, from);
    if ((!best || c->inliers > best->inliers) && holds(region, box, *c)) best = c, bestFrom = from;
  }
  if (!best || best->inliers < 3) return std::nullopt;
  refine(pts, opt_.tolerance, bestFrom, best->span, *best);
  if (!(best->radius >= smallest && best->radius <= largest)) return std::nullopt;
  double from = 0;
  longestArc(pts, *best, from);
  if (best->inliers < opt_.minInliers || best->span < minSpan || !holds(region, box, *best)) return std::nullopt;
  return best;
}

}  // namespace wb::vision
