// SPDX-License-Identifier: Apache-2.0
#include "vision/SyntheticScene.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "kinematics/ForwardKinematics.hpp"

namespace wb::vision {

namespace {
/// Fill the convex hull of the projected corners (every corner in front of the camera).
void fillProjected(const Camera& c, cv::Mat& img, const std::vector<Eigen::Vector3d>& corners, const cv::Scalar& col) {
  std::vector<cv::Point> pts;
  for (const auto& X : corners) {
    Eigen::Vector2d px;
    if (!c.project(X, px)) return;
    pts.emplace_back(cvRound(px.x() * 16), cvRound(px.y() * 16));  // 4 fractional bits
  }
  std::vector<cv::Point> hull;
  cv::convexHull(pts, hull);
  cv::fillConvexPoly(img, hull, col, cv::LINE_AA, 4);
}

/// Apparent radius [px] of a sphere of radius r at distance depth.
double pixelRadius(const Camera& c, double r, double depth) { return c.K(0, 0) * r / std::max(depth, 1e-6); }
}  // namespace

SceneOptions litCell() {
  SceneOptions o;
  o.lighting.enabled = true;
  o.lighting.toLight = Eigen::Vector3d(-0.6, 0.3, 0.75);
  o.noise = 2.0;
  o.blur = 0.6;
  o.gainDrift = 0.03;
  o.tableTexture = 6.0;
  return o;
}

SyntheticScene::SyntheticScene(const model::RobotModel& m, SceneOptions opt, unsigned seed)
    : m_(m), opt_(std::move(opt)), rng_(seed == 0 ? 1 : seed), ws_(m), q_(m.readyPose()) {}

void SyntheticScene::setPose(const Eigen::VectorXd& q) {
  if (q.size() == m_.dof()) q_ = q;
}

void SyntheticScene::drawArm(const Camera& c, cv::Mat& img, const cv::Scalar& colour, int extraPx) const {
  kinematics::forwardKinematics(m_, q_, ws_, true);
  std::vector<Eigen::Vector3d> pts;
  for (const auto& f : ws_.frames) pts.push_back(f.p);
  pts.push_back(ws_.tool.p);
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    Eigen::Vector2d a, b;
    if (!c.project(pts[i], a) || !c.project(pts[i + 1], b)) continue;
    const double depth = 0.5 * ((c.R * pts[i] + c.t).z() + (c.R * pts[i + 1] + c.t).z());
    const int thick = std::max(1, static_cast<int>(std::lround(2 * pixelRadius(c, opt_.linkRadius, depth)))) + 2 * extraPx;
    cv::line(img, cv::Point2d(a.x(), a.y()), cv::Point2d(b.x(), b.y()), colour, thick, cv::LINE_AA);
  }
}

void SyntheticScene::addGrain(const Camera& c, cv::Mat& img, double plane) {
  constexpr int kSize = 360;  // texels over the table top: 2.5 mm each on the default table
  if (grain_.empty()) {
    cv::RNG rng(20261222);  // one table for every camera and seed
    grain_.create(kSize, kSize, CV_32F);
    rng.fill(grain_, cv::RNG::NORMAL, 0.0, 1.0);
    // Grains of about 2 cm, drawn out along x as in wood or a laminate.
    cv::GaussianBlur(grain_, grain_, cv::Size(), 12.0, 3.0);
    cv::Scalar mean, sd;
    cv::meanStdDev(grain_, mean, sd);
    grain_ = (grain_ - mean[0]) / std::max(sd[0], 1e-9);
  }
  // The camera and the table stand still: each camera's warped grain is made once.
  const double amplitude = opt_.tableTexture * plane;  // a change of albedo, lit like the table
  auto same = [&](const GrainView& g) {
    return g.K == c.K && g.R == c.R && g.t == c.t && g.dist == c.dist && g.up.size() == img.size() && g.amplitude == amplitude &&
           g.centre == opt_.tableCentre && g.halfX == opt_.tableHalfX && g.halfY == opt_.tableHalfY;
  };
  auto it = std::find_if(grainViews_.begin(), grainViews_.end(), same);
  if (it == grainViews_.end()) {
    if (grainViews_.size() >= 8) grainViews_.erase(grainViews_.begin());  // a moving camera: keep the latest
    GrainView g{c.K, c.R, c.t, c.dist, amplitude, opt_.tableCentre, opt_.tableHalfX, opt_.tableHalfY, {}, {}};
    // The table top is a plane: a perspective warp carries the texture into the image.
    const Eigen::Vector3d& tc = opt_.tableCentre;
    std::vector<cv::Point2f> from = {{0, 0}, {kSize, 0}, {kSize, kSize}, {0, kSize}}, to;
    for (const Eigen::Vector3d& corner :
         {Eigen::Vector3d(-opt_.tableHalfX, -opt_.tableHalfY, 0), Eigen::Vector3d(opt_.tableHalfX, -opt_.tableHalfY, 0),
          Eigen::Vector3d(opt_.tableHalfX, opt_.tableHalfY, 0), Eigen::Vector3d(-opt_.tableHalfX, opt_.tableHalfY, 0)}) {
      Eigen::Vector2d px;
      if (!c.project(tc + corner, px)) break;  // the table crosses the camera's plane: left plain
      to.emplace_back(static_cast<float>(px.x()), static_cast<float>(px.y()));
    }
    g.up = cv::Mat::zeros(img.size(), CV_8UC3);
    g.down = cv::Mat::zeros(img.size(), CV_8UC3);
    if (to.size() == 4) {
      cv::Mat warped;
      cv::warpPerspective(grain_, warped, cv::getPerspectiveTransform(from, to), img.size(), cv::INTER_LINEAR,
                          cv::BORDER_CONSTANT, cv::Scalar(0));
      warped *= amplitude;
      cv::Mat up, down;
      cv::max(warped, 0.0, up);
      cv::max(-warped, 0.0, down);
      up.convertTo(up, CV_8U);
      down.convertTo(down, CV_8U);
      cv::cvtColor(up, g.up, cv::COLOR_GRAY2BGR);
      cv::cvtColor(down, g.down, cv::COLOR_GRAY2BGR);
    }
    grainViews_.push_back(std::move(g));
    it = std::prev(grainViews_.end());
  }
  cv::add(img, it->up, img);  // saturating, as the sensor does
  cv::subtract(img, it->down, img);
}

cv::Mat SyntheticScene::render(const Camera& c) {
  const Lighting& light = opt_.lighting;
  const double plane = light.enabled ? lambert(light, Eigen::Vector3d::UnitZ()) : 1.0;
  auto lit = [](const cv::Scalar& s, double f) { return cv::Scalar(s[0] * f, s[1] * f, s[2] * f); };
  cv::Mat img(c.height, c.width, CV_8UC3, lit(opt_.floorColour, plane));
  const Eigen::Vector3d& tc = opt_.tableCentre;
  if (opt_.table)
    fillProjected(c, img,
                  {tc + Eigen::Vector3d(-opt_.tableHalfX, -opt_.tableHalfY, 0),
                   tc + Eigen::Vector3d(opt_.tableHalfX, -opt_.tableHalfY, 0),
                   tc + Eigen::Vector3d(opt_.tableHalfX, opt_.tableHalfY, 0),
                   tc + Eigen::Vector3d(-opt_.tableHalfX, opt_.tableHalfY, 0)},
                  lit(opt_.tableColour, plane));
  if (opt_.table && opt_.tableTexture > 0) addGrain(c, img, plane);
  kinematics::forwardKinematics(m_, q_, ws_, true);
  if (light.enabled && light.shadows) {
    std::vector<Caster> casters;
    for (const auto& s : spheres_) casters.push_back({Caster::Sphere, s.centre, Eigen::Vector3d::Zero(), s.radius});
    for (const auto& b : boxes_) casters.push_back({Caster::Box, b.centre, b.halfSize, 0.0});
    for (std::size_t i = 0; i < ws_.frames.size(); ++i)
      casters.push_back({Caster::Capsule, ws_.frames[i].p, i + 1 < ws_.frames.size() ? ws_.frames[i + 1].p : ws_.tool.p,
                         opt_.linkRadius});
    castShadows(c, light, tc.z(), casters, img);
  }
  // Painter's order: farthest first, the arm drawn where its depth falls among the objects
  // (as one item at its mean depth: the cell's objects are small beside it).
  struct Item {
    double depth;
    int kind, index;  // 0 sphere, 1 box, 2 arm
  };
  std::vector<Item> items;
  for (std::size_t i = 0; i < spheres_.size(); ++i)
    items.push_back({(c.R * spheres_[i].centre + c.t).z(), 0, static_cast<int>(i)});
  for (std::size_t i = 0; i < boxes_.size(); ++i) items.push_back({(c.R * boxes_[i].centre + c.t).z(), 1, static_cast<int>(i)});
  Eigen::Vector3d armMid = Eigen::Vector3d::Zero();
  for (const auto& f : ws_.frames) armMid += f.p;
  armMid /= static_cast<double>(ws_.frames.size());
  items.push_back({(c.R * armMid + c.t).z(), 2, 0});
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.depth > b.depth; });
  for (const auto& it : items) {
    if (it.kind == 2) {
      drawArm(c, img, opt_.armColour, 0);
    } else if (it.kind == 0) {
      const auto& s = spheres_[static_cast<std::size_t>(it.index)];
      if (light.enabled) {
        drawLitSphere(c, light, s.centre, s.radius, s.colour, img);
        continue;
      }
      Eigen::Vector2d px;
      if (!c.project(s.centre, px)) continue;
      const double r = pixelRadius(c, s.radius, it.depth);
      cv::circle(img, cv::Point(cvRound(px.x() * 16), cvRound(px.y() * 16)), cvRound(r * 16), s.colour, cv::FILLED, cv::LINE_AA,
                 4);
    } else {
      const auto& b = boxes_[static_cast<std::size_t>(it.index)];
      if (light.enabled) {
        drawLitBox(c, light, b.centre, b.halfSize, b.colour, img);
        continue;
      }
      std::vector<Eigen::Vector3d> corners;
      corners.reserve(8);
      for (int k = 0; k < 8; ++k)
        corners.push_back(b.centre +
                          Eigen::Vector3d((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1).cwiseProduct(b.halfSize));
      fillProjected(c, img, corners, b.colour);
    }
  }
  if (opt_.blur > 0) cv::GaussianBlur(img, img, cv::Size(), opt_.blur);
  const double gain = opt_.gain * (1 + opt_.gainDrift * std::sin(0.9 * static_cast<double>(frame_++)));
  if (gain != 1.0) img.convertTo(img, -1, gain, 0);
  if (opt_.noise > 0) {
    cv::Mat n(img.size(), CV_16SC3);
    rng_.fill(n, cv::RNG::NORMAL, 0.0, opt_.noise);
    cv::Mat wide;
    img.convertTo(wide, CV_16SC3);
    wide += n;
    wide.convertTo(img, CV_8UC3);  // saturates
  }
  return img;
}

cv::Mat SyntheticScene::armMask(const Camera& c, int marginPx) const {
  cv::Mat mask(c.height, c.width, CV_8UC1, cv::Scalar(0));
  drawArm(c, mask, cv::Scalar(255), marginPx);
  return mask;
}

}  // namespace wb::vision
