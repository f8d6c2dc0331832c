// SPDX-License-Identifier: Apache-2.0
#include "vision/SceneLighting.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace wb::vision {

namespace {

Eigen::Vector3d unit(const Eigen::Vector3d& v) { return v.norm() > 0 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::UnitZ(); }

/// The pixel rectangle (clipped to the image) that holds the projections of `pts`; empty if
/// any point is behind the camera.
cv::Rect projectedRect(const Camera& c, const std::vector<Eigen::Vector3d>& pts, int pad) {
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const auto& p : pts) {
    Eigen::Vector2d px;
    if (!c.project(p, px)) return {};
    x0 = std::min(x0, px.x()), y0 = std::min(y0, px.y()), x1 = std::max(x1, px.x()), y1 = std::max(y1, px.y());
  }
  const cv::Rect r(cv::Point(static_cast<int>(std::floor(x0)) - pad, static_cast<int>(std::floor(y0)) - pad),
                   cv::Point(static_cast<int>(std::ceil(x1)) + pad + 1, static_cast<int>(std::ceil(y1)) + pad + 1));
  return r & cv::Rect(0, 0, c.width, c.height);
}

/// Smallest t >= 0 where the ray o + t d enters the sphere, or -1.
double hitSphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& centre, double r) {
  const Eigen::Vector3d oc = o - centre;
  const double b = oc.dot(d), cc = oc.squaredNorm() - r * r, disc = b * b - cc;
  if (disc < 0) return -1;
  const double s = std::sqrt(disc), t0 = -b - s, t1 = -b + s;
  return t0 >= 0 ? t0 : (t1 >= 0 ? t1 : -1);
}

/// Does the ray o + t d (t > 0) meet the caster?
bool blocks(const Caster& k, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  switch (k.kind) {
    case Caster::Sphere:
      return hitSphere(o, d, k.a, k.radius) > 1e-9;
    case Caster::Box: {  // slabs
      double t0 = 1e-9, t1 = 1e30;
      for (int i = 0; i < 3; ++i) {
        const double lo = k.a[i] - k.b[i], hi = k.a[i] + k.b[i];
        if (std::abs(d[i]) < 1e-12) {
          if (o[i] < lo || o[i] > hi) return false;
          continue;
        }
        double ta = (lo - o[i]) / d[i], tb = (hi - o[i]) / d[i];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta), t1 = std::min(t1, tb);
        if (t0 > t1) return false;
      }
      return true;
    }
    case Caster::Capsule: {  // distance between the ray and the segment below the radius
      const Eigen::Vector3d u = k.b - k.a, w = o - k.a;
      const double aa = d.dot(d), bb = d.dot(u), cc = u.dot(u), dd = d.dot(w), ee = u.dot(w);
      const double den = aa * cc - bb * bb;
      double s = den > 1e-12 ? std::clamp((bb * ee - cc * dd) / den, 0.0, 1e30) : 0.0;
      double v = cc > 1e-12 ? std::clamp((ee + s * bb) / cc, 0.0, 1.0) : 0.0;
      s = std::max(0.0, (v * bb - dd) / aa);  // the ray's point nearest the clamped segment point
      return (o + s * d - (k.a + v * u)).norm() < k.radius && s > 1e-9;
    }
  }
  return false;
}

}  // namespace

double lambert(const Lighting& l, const Eigen::Vector3d& n) {
  return l.ambient + (1 - l.ambient) * std::max(0.0, n.dot(unit(l.toLight)));
}

void castShadows(const Camera& c, const Lighting& l, double planeZ, const std::vector<Caster>& casters, cv::Mat& img) {
  const Eigen::Vector3d L = unit(l.toLight);
  if (L.z() <= 1e-3) return;  // a light at the horizon: no shadow drawn
  const double lit = lambert(l, Eigen::Vector3d::UnitZ()), dark = l.ambient / lit;
  const Eigen::Vector3d eye = c.centre();
  cv::Mat done(img.size(), CV_8UC1, cv::Scalar(0));
  for (const auto& k : casters) {
    // Where the caster's extreme points fall on the plane along the light: the shadow's rect.
    std::vector<Eigen::Vector3d> ends;
    const double r = k.kind == Caster::Box ? k.b.norm() : k.radius;
    for (const Eigen::Vector3d& p : {k.a, k.kind == Caster::Capsule ? k.b : k.a}) {
      if (p.z() + r < planeZ) continue;  // below the plane: no shadow on it
      const Eigen::Vector3d s = p - L * ((p.z() - planeZ) / L.z());
      for (int dx : {-1, 1})
        for (int dy : {-1, 1}) ends.push_back(s + Eigen::Vector3d(dx * r / L.z(), dy * r / L.z(), 0));
    }
    if (ends.empty()) continue;
    const cv::Rect box = projectedRect(c, ends, 1);
    for (int y = box.y; y < box.y + box.height; ++y) {
      cv::Vec3b* row = img.ptr<cv::Vec3b>(y);
      unsigned char* mark = done.ptr<unsigned char>(y);
      for (int x = box.x; x < box.x + box.width; ++x) {
        if (mark[x]) continue;
        const Ray ray = c.ray(Eigen::Vector2d(x + 0.5, y + 0.5));
        if (std::abs(ray.dir.z()) < 1e-9) continue;
        const double t = (planeZ - eye.z()) / ray.dir.z();
        if (t <= 0) continue;
        if (!blocks(k, ray.origin + t * ray.dir, L)) continue;
        mark[x] = 255;
        for (int ch = 0; ch < 3; ++ch) row[x][ch] = cv::saturate_cast<unsigned char>(row[x][ch] * dark);
      }
    }
  }
}

void drawLitSphere(const Camera& c, const Lighting& l, const Eigen::Vector3d& centre, double radius, const cv::Scalar& bgr,
                   cv::Mat& img) {
  const Eigen::Vector3d eye = c.centre(), L = unit(l.toLight);
  std::vector<Eigen::Vector3d> corners;
  const Eigen::Vector3d x = c.R.row(0).transpose(), y = c.R.row(1).transpose();
  for (int dx : {-1, 1})
    for (int dy : {-1, 1}) corners.push_back(centre + 1.15 * radius * (dx * x + dy * y));
  const cv::Rect box = projectedRect(c, corners, 2);
  for (int v = box.y; v < box.y + box.height; ++v) {
    cv::Vec3b* row = img.ptr<cv::Vec3b>(v);
    for (int u = box.x; u < box.x + box.width; ++u) {
      // 2 x 2 samples per pixel: smooth edges, as a lens and a sensor give.
      double acc[3] = {0, 0, 0};
      int hits = 0;
      for (double sy : {0.25, 0.75})
        for (double sx : {0.25, 0.75}) {
          const Ray ray = c.ray(Eigen::Vector2d(u + sx, v + sy));
          const double t = hitSphere(ray.origin, ray.dir, centre, radius);
          if (t < 0) {
            for (int ch = 0; ch < 3; ++ch) acc[ch] += row[u][ch];
            continue;
          }
          ++hits;
          const Eigen::Vector3d P = ray.origin + t * ray.dir, n = (P - centre) / radius;
          const double shade = lambert(l, n);
          const Eigen::Vector3d view = (eye - P).normalized(), refl = 2 * n.dot(L) * n - L;
          const double spec = n.dot(L) > 0 ? l.specular * 255 * std::pow(std::max(0.0, refl.dot(view)), l.shininess) : 0.0;
          for (int ch = 0; ch < 3; ++ch) acc[ch] += bgr[ch] * shade + spec;
        }
      if (hits == 0) continue;
      for (int ch = 0; ch < 3; ++ch) row[u][ch] = cv::saturate_cast<unsigned char>(acc[ch] / 4);
    }
  }
}

void drawLitBox(const Camera& c, const Lighting& l, const Eigen::Vector3d& centre, const Eigen::Vector3d& half,
                const cv::Scalar& bgr, cv::Mat& img) {
  const Eigen::Vector3d eye = c.centre();
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      const Eigen::Vector3d faceCentre = centre + sign * half[axis] * n.cwiseAbs();
      if ((eye - faceCentre).dot(n) <= 0) continue;  // facing away
      const int i = (axis + 1) % 3, j = (axis + 2) % 3;
      std::vector<cv::Point> pts;
      for (auto [si, sj] : {std::pair{-1, -1}, std::pair{1, -1}, std::pair{1, 1}, std::pair{-1, 1}}) {
        Eigen::Vector3d p = faceCentre;
        p[i] += si * half[i];
        p[j] += sj * half[j];
        Eigen::Vector2d px;
        if (!c.project(p, px)) return;
        pts.emplace_back(cvRound(px.x() * 16), cvRound(px.y() * 16));
      }
      const double s = lambert(l, n);
      cv::fillConvexPoly(img, pts, cv::Scalar(bgr[0] * s, bgr[1] * s, bgr[2] * s), cv::LINE_AA, 4);
    }
}

}  // namespace wb::vision
