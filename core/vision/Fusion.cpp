// SPDX-License-Identifier: Apache-2.0
#include "vision/Fusion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>

#include "vision/SilhouetteSphere.hpp"
#include "vision/Triangulation.hpp"

namespace wb::vision {

namespace {
struct Member {
  std::size_t view, blob;
};

/// The same object's colour in two views: chromaticity within `tolerance`, brightness within
/// a factor `ratio`.
bool sameColour(const Blob& a, const Blob& b, double tolerance, double ratio) {
  const double sa = a.meanBgr[0] + a.meanBgr[1] + a.meanBgr[2] + 1.0, sb = b.meanBgr[0] + b.meanBgr[1] + b.meanBgr[2] + 1.0;
  if (sa > ratio * sb || sb > ratio * sa) return false;
  return cv::norm(a.meanBgr * (1.0 / sa) - b.meanBgr * (1.0 / sb)) <= tolerance;
}

/// The blob's radius in the world at point X [m].
double worldRadius(const CameraBlobs& v, const Blob& b, const Eigen::Vector3d& X) {
  const Camera& c = *v.camera;
  return b.radius * std::max((c.R * X + c.t).z(), 1e-6) / c.K(0, 0);
}

/// Distance from X to the blob's viewing ray [m].
double rayDistance(const CameraBlobs& v, const Blob& b, const Eigen::Vector3d& X) {
  const Ray r = v.camera->ray(b.centroid);
  const Eigen::Vector3d w = X - r.origin;
  return (w - w.dot(r.dir) * r.dir).norm();
}

int cameraNumber(const std::vector<CameraBlobs>& views, std::size_t v) {
  return views[v].index >= 0 ? views[v].index : static_cast<int>(v);
}

std::string millimetres(double m) {
  char b[32];
  std::snprintf(b, sizeof b, "%.0f mm", m * 1e3);
  return b;
}
std::string pixels(double px) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f px", px);
  return b;
}

/// A triangulated group and its score.
struct Trial {
  std::vector<Member> group;
  Triangulation t;
  double bound = 0;  ///< px, the reprojection it had to stay within
  int whole = 0;     ///< members trusted for the centre: not partial, not oversized
  std::vector<char> trusted;  ///< per member of `group`
};

/// The better of two groups: more whole blobs, then more blobs, then a lower error.
bool better(const Trial& x, const Trial& y) {
  if (x.whole != y.whole) return x.whole > y.whole;
  if (x.group.size() != y.group.size()) return x.group.size() > y.group.size();
  return x.t.midpointReprojection < y.t.midpointReprojection;
}

}  // namespace

Fusion::Fusion(FusionOptions opt) : opt_(opt) {}

const std::vector<FusedObject>& Fusion::update(const std::vector<CameraBlobs>& views, double now) {
  auto observations = [&](const std::vector<Member>& g, bool wholeOnly) {
    std::vector<Observation> obs;
    for (const auto& m : g) {
      const Blob& b = views[m.view].blobs[m.blob];
      if (!wholeOnly || !b.partial) obs.push_back({views[m.view].camera, b.centroid});
    }
    return obs;
  };
  auto gate = [&](const Member& m, const Eigen::Vector3d& X) {
    return std::max(opt_.maxGap, opt_.gapScale * worldRadius(views[m.view], views[m.view].blobs[m.blob], X));
  };
  auto colourOk = [&](const Blob& a, const Blob& b) {
    return opt_.colourTolerance < 0 || sameColour(a, b, opt_.colourTolerance, opt_.brightnessRatio);
  };
  // Half the blob's larger side in the world at X [m]: its extent, which a merged blob or an
  // untaken shadow stretches more than its area.
  auto extent = [&](const Member& m, const Eigen::Vector3d& X) {
    const Camera& c = *views[m.view].camera;
    const cv::Rect& box = views[m.view].blobs[m.blob].box;
    return 0.5 * std::max(box.width, box.height) * std::max((c.R * X + c.t).z(), 1e-6) / c.K(0, 0);
  };
  // Triangulate a group: on its trusted blobs when two or more are, else on all. Partial blobs
  // are not trusted, nor, with two others left, a whole blob whose extent at the point is
  // mergedExtent times the others' median radius (it holds more than the object).
  auto evaluate = [&](const std::vector<Member>& g) -> std::optional<Trial> {
    std::vector<char> trusted(g.size());
    for (std::size_t k = 0; k < g.size(); ++k) trusted[k] = views[g[k].view].blobs[g[k].blob].partial ? 0 : 1;
    auto solve = [&]() {
      std::vector<Observation> obs;
      for (std::size_t k = 0; k < g.size(); ++k)
        if (trusted[k]) obs.push_back({views[g[k].view].camera, views[g[k].view].blobs[g[k].blob].centroid});
      if (obs.size() < 2) obs = observations(g, false);
      return triangulate(obs);
    };
    auto t = solve();
    if (!t) return std::nullopt;
    if (std::count(trusted.begin(), trusted.end(), 1) >= 3) {
      std::vector<char> kept = trusted;
      std::vector<double> radii;
      for (std::size_t k = 0; k < g.size(); ++k) {
        if (!trusted[k]) continue;
        radii.clear();  // the others' median radius
        for (std::size_t o = 0; o < g.size(); ++o)
          if (o != k && trusted[o]) radii.push_back(worldRadius(views[g[o].view], views[g[o].view].blobs[g[o].blob], t->midpoint));
        std::nth_element(radii.begin(), radii.begin() + static_cast<long>(radii.size() / 2), radii.end());
        if (extent(g[k], t->midpoint) > opt_.mergedExtent * radii[radii.size() / 2]) kept[k] = 0;
      }
      if (std::count(kept.begin(), kept.end(), 1) >= 2 && kept != trusted) {
        trusted = kept;
        t = solve();
        if (!t) return std::nullopt;
      }
    }
    double meanRadius = 0;
    for (const auto& m : g) meanRadius += views[m.view].blobs[m.blob].radius;
    meanRadius /= static_cast<double>(g.size());
    Trial tr{g, *t, std::max(opt_.maxReprojection, opt_.reprojectionScale * meanRadius), 0, trusted};
    tr.whole = static_cast<int>(std::count(trusted.begin(), trusted.end(), 1));
    // Every member's ray, partial ones too, passes within its gate of the point.
    for (const auto& m : g)
      if (rayDistance(views[m.view], views[m.view].blobs[m.blob], t->midpoint) > gate(m, t->midpoint)) return std::nullopt;
    if (t->midpointReprojection > tr.bound) return std::nullopt;
    return tr;
  };

  // Hypotheses: pairs of colour-compatible blobs of two cameras whose rays meet within the gate.
  // Each pair offers its best group, and, after those, every group that holds the pair itself:
  // two balls of one colour on one epipolar line give every pair the same best group, and a
  // ball that one camera does not see (hidden by the other) shares that camera's blob with
  // it; the second ball's own pairing must still stand once the first has taken its blobs.
  std::vector<Trial> best, second;
  for (std::size_t i = 0; i < views.size(); ++i)
    for (std::size_t j = i + 1; j < views.size(); ++j)
      for (std::size_t a = 0; a < views[i].blobs.size(); ++a)
        for (std::size_t b = 0; b < views[j].blobs.size(); ++b) {
          const Blob &ba = views[i].blobs[a], &bb = views[j].blobs[b];
          if (!colourOk(ba, bb)) continue;
          const auto mp = midpoint(views[i].camera->ray(ba.centroid), views[j].camera->ray(bb.centroid));
          if (!mp || mp->gap > std::max(gate({i, a}, mp->point), gate({j, b}, mp->point))) continue;
          // Every camera's candidates near the hypothesis (the pair's own blobs among them).
          std::vector<std::vector<std::size_t>> offer(views.size());
          for (std::size_t k = 0; k < views.size(); ++k)
            for (std::size_t c = 0; c < views[k].blobs.size(); ++c) {
              const Blob& blob = views[k].blobs[c];
              if (colourOk(blob, ba) && rayDistance(views[k], blob, mp->point) <= 2 * gate({k, c}, mp->point))
                offer[k].push_back(c);
            }
          // Every subset: for each camera none or one of its candidates (few cameras, few blobs).
          std::optional<Trial> top;  // the best group
          std::vector<Trial> own;    // the groups that hold the pair
          std::vector<Member> g;
          std::function<void(std::size_t)> walk = [&](std::size_t k) {
            if (k == views.size()) {
              if (g.size() < 2) return;
              const auto tr = evaluate(g);
              if (!tr) return;
              if (!top || better(*tr, *top)) top = tr;
              bool holdsA = false, holdsB = false;
              for (const auto& m : g) {
                holdsA = holdsA || (m.view == i && m.blob == a);
                holdsB = holdsB || (m.view == j && m.blob == b);
              }
              if (holdsA && holdsB) own.push_back(*tr);
              return;
            }
            walk(k + 1);
            for (std::size_t c : offer[k]) {
              g.push_back({k, c});
              walk(k + 1);
              g.pop_back();
            }
          };
          walk(0);
          if (top) best.push_back(*top);
          // The best group among them too: once taken, or refused for want of free blobs,
          // its blobs stay used, so the second pass passes over it.
          for (auto& tr : own) second.push_back(std::move(tr));
        }
  // The strongest hypotheses first (more whole blobs, more cameras, lower error); each blob once.
  std::sort(best.begin(), best.end(), better);
  std::vector<std::vector<bool>> used(views.size());
  for (std::size_t i = 0; i < views.size(); ++i) used[i].assign(views[i].blobs.size(), false);
  std::vector<FusedObject> fresh;
  // Take a group as an object when its blobs are free. `apart`: only where it does not
  // overlap an object found already (solid objects do not interpenetrate; a crossed pairing
  // of two balls lies inside one of them).
  auto take = [&](const Trial& tr, bool apart) {
    bool free = true;
    for (const auto& m : tr.group) free = free && !used[m.view][m.blob];
    if (!free) return;
    if (apart) {
      double r = 1e9;
      for (std::size_t k = 0; k < tr.group.size(); ++k)
        if (tr.trusted[k] || tr.whole == 0)
          r = std::min(r, worldRadius(views[tr.group[k].view], views[tr.group[k].view].blobs[tr.group[k].blob], tr.t.midpoint));
      for (const auto& f : fresh)
        if ((f.centre - tr.t.midpoint).norm() < opt_.apart * (f.radius + r)) return;
    }
    if (std::isfinite(opt_.floorZ)) {  // flat on the table: a shadow or a mark, not an obstacle
      double r = 0;  // of the blobs trusted for the centre: a merged one is larger than the object
      for (std::size_t k = 0; k < tr.group.size(); ++k)
        if (tr.trusted[k] || tr.whole == 0)
          r = std::max(r, worldRadius(views[tr.group[k].view], views[tr.group[k].view].blobs[tr.group[k].blob], tr.t.midpoint));
      if (tr.t.midpoint.z() - opt_.floorZ < 0.5 * r) {
        for (const auto& m : tr.group) used[m.view][m.blob] = true;
        return;
      }
    }
    for (const auto& m : tr.group) used[m.view][m.blob] = true;
    FusedObject o;
    const Triangulation& t = tr.t;
    o.centre = t.midpoint;
    o.dlt = t.dlt;
    o.gap = t.largestGap;
    o.reprojection = t.midpointReprojection;
    o.dltReprojection = t.dltReprojection;
    for (const auto& m : tr.group) o.views.push_back(cameraNumber(views, m.view));
    std::sort(o.views.begin(), o.views.end());
    o.cameras = static_cast<int>(tr.group.size());
    o.confidence = static_cast<double>(tr.group.size()) / static_cast<double>(views.size());
    o.stamp = now;
    // The largest sphere every whole blob allows; only partial blobs: the largest they show.
    double whole = 1e9, partial = 0;
    for (const auto& m : tr.group) {
      const Blob& b = views[m.view].blobs[m.blob];
      const double r = worldRadius(views[m.view], b, t.midpoint);
      if (b.partial) partial = std::max(partial, r);
      else whole = std::min(whole, r);
    }
    o.radius = whole < 1e9 ? std::max(whole, partial) : partial;
    // The largest sphere every whole silhouette holds, where it agrees with the extents:
    // silhouettes that lack part of the object (a dark side taken for shadow) hold a smaller
    // one, and two views' cones alone a larger one.
    std::vector<SilhouetteView> sil;
    for (const auto& m : tr.group) {
      const Blob& b = views[m.view].blobs[m.blob];
      if (!b.partial && !b.silhouette.empty()) sil.push_back({views[m.view].camera, b.silhouette, b.silhouetteBox});
    }
    if (sil.size() >= 2) {
      const auto s = fitSphereToSilhouettes(sil, t.midpoint, std::clamp(2 * o.radius, 0.02, 0.12));
      if (s && s->radius >= (1 - opt_.silhouetteAgreement) * o.radius && s->radius <= (1 + opt_.silhouetteAgreement) * o.radius) {
        o.radius = s->radius;
        o.silhouetteRadius = true;
      }
    }
    // Why the other cameras are not in the group.
    for (std::size_t k = 0; k < views.size(); ++k) {
      bool in = false;
      for (const auto& m : tr.group) in = in || m.view == k;
      if (in) continue;
      FusedObject::LeftOut why{cameraNumber(views, k), {}};
      double nearest = 1e9;
      std::size_t nearestBlob = 0;
      for (std::size_t c = 0; c < views[k].blobs.size(); ++c) {
        const Blob& blob = views[k].blobs[c];
        if (!colourOk(blob, views[tr.group[0].view].blobs[tr.group[0].blob])) continue;
        const double d = rayDistance(views[k], blob, t.midpoint);
        if (d < nearest) nearest = d, nearestBlob = c;
      }
      if (nearest >= 1e9) {
        why.why = "no blob of its colour";
      } else if (used[k][nearestBlob] && nearest <= gate({k, nearestBlob}, t.midpoint)) {
        why.why = "its blob belongs to another object";
      } else if (nearest > gate({k, nearestBlob}, t.midpoint)) {
        why.why = "its nearest blob's ray passes " + millimetres(nearest) + " away (gate " +
                  millimetres(gate({k, nearestBlob}, t.midpoint)) + ")";
      } else {
        auto g = tr.group;
        g.push_back({k, nearestBlob});
        std::vector<Observation> obs = observations(g, false);
        const auto tt = triangulate(obs);
        why.why = tt ? "its blob would raise the reprojection to " + pixels(tt->midpointReprojection) + " (bound " +
                           pixels(tr.bound) + ")"
                     : "its blob's ray is parallel to the others";
      }
      o.leftOut.push_back(why);
    }
    fresh.push_back(std::move(o));
  };
  for (const auto& tr : best) take(tr, false);
  std::sort(second.begin(), second.end(), better);
  if (opt_.apart > 0)
    for (const auto& tr : second) take(tr, true);

  // An object that touches or overlaps another in every view but one: a whole blob is left
  // over in one camera, and in the others a blob that holds more than one object. Such a
  // blob's silhouette still holds each of them, so the sphere that the leftover blob's and
  // those silhouettes hold is the object, when it agrees with the leftover blob.
  for (std::size_t i = 0; i < views.size(); ++i)
    for (std::size_t a = 0; a < views[i].blobs.size(); ++a) {
      const Blob& ba = views[i].blobs[a];
      if (used[i][a] || ba.partial || ba.silhouette.empty()) continue;
      const Ray ra = views[i].camera->ray(ba.centroid);
      // Its ray through an object found already: that object's view, left out of its group.
      bool known = false;
      for (const auto& f : fresh) {
        const Eigen::Vector3d w = f.centre - ra.origin;
        known = known || (w - w.dot(ra.dir) * ra.dir).norm() < f.radius;
      }
      if (known) continue;
      std::vector<SilhouetteView> sil{{views[i].camera, ba.silhouette, ba.silhouetteBox}};
      std::vector<std::size_t> cams{i};
      std::optional<Eigen::Vector3d> start;
      for (std::size_t k = 0; k < views.size(); ++k) {
        if (k == i) continue;
        double nearest = 1e9;
        std::size_t pick = 0;
        Eigen::Vector3d at;
        for (std::size_t c = 0; c < views[k].blobs.size(); ++c) {
          const Blob& bc = views[k].blobs[c];
          if (!colourOk(ba, bc) || bc.silhouette.empty() || bc.partial) continue;  // a cut silhouette may not hold it
          const auto mp = midpoint(ra, views[k].camera->ray(bc.centroid));
          if (!mp) continue;
          const double size = extent({k, c}, mp->point);
          if (size < opt_.mergedExtent * worldRadius(views[i], ba, mp->point) || mp->gap > size) continue;
          if (mp->gap < nearest) nearest = mp->gap, pick = c, at = mp->point;
        }
        if (nearest >= 1e9) continue;
        const Blob& bc = views[k].blobs[pick];
        sil.push_back({views[k].camera, bc.silhouette, bc.silhouetteBox});
        cams.push_back(k);
        if (!start) start = at;
      }
      if (sil.size() < 2) continue;
      const auto fit = fitSphereToSilhouettes(sil, *start, std::clamp(4 * worldRadius(views[i], ba, *start), 0.02, 0.12));
      if (!fit) continue;
      const double own = worldRadius(views[i], ba, fit->centre);
      Eigen::Vector2d px;
      if (fit->radius < (1 - opt_.silhouetteAgreement) * own || fit->radius > (1 + opt_.silhouetteAgreement) * own ||
          !views[i].camera->project(fit->centre, px) || (px - ba.centroid).norm() > 0.5 * ba.radius)
        continue;
      if (std::isfinite(opt_.floorZ) && fit->centre.z() - opt_.floorZ < 0.5 * fit->radius) continue;
      used[i][a] = true;
      FusedObject o;
      o.centre = o.dlt = fit->centre;
      o.radius = fit->radius;
      o.silhouetteRadius = true;
      o.stamp = now;
      o.cameras = static_cast<int>(cams.size());
      o.confidence = static_cast<double>(cams.size()) / static_cast<double>(views.size());
      o.reprojection = o.dltReprojection = (px - ba.centroid).norm();
      for (std::size_t k : cams) o.views.push_back(cameraNumber(views, k));
      std::sort(o.views.begin(), o.views.end());
      for (std::size_t k = 0; k < views.size(); ++k)
        if (std::find(cams.begin(), cams.end(), k) == cams.end())
          o.leftOut.push_back({cameraNumber(views, k), "none of its blobs holds it with another object"});
      o.merged = true;
      fresh.push_back(std::move(o));
    }

  // Keep what is no longer seen for a while, marked stale.
  std::vector<FusedObject> next = fresh;
  for (const auto& old : objects_) {
    bool seen = false;
    for (const auto& f : fresh) seen = seen || (f.centre - old.centre).norm() < opt_.matchDistance;
    if (!seen && now - old.stamp <= opt_.holdTime) {
      FusedObject s = old;
      s.stale = true;
      s.confidence = 0;
      next.push_back(s);
    }
  }
  objects_ = std::move(next);
  return objects_;
}

world::ObstacleSet toObstacleSet(const std::vector<FusedObject>& objects, double stamp, double margin) {
  std::vector<const FusedObject*> order;
  order.reserve(objects.size());
  for (const auto& o : objects) order.push_back(&o);
  std::stable_sort(order.begin(), order.end(),
                   [](const FusedObject* a, const FusedObject* b) { return a->confidence > b->confidence; });
  world::ObstacleSet set;
  set.stamp = stamp;
  for (const FusedObject* o : order) {
    if (set.count == world::ObstacleSet::kMax) break;
    set.spheres[static_cast<std::size_t>(set.count++)] = {o->centre.x(), o->centre.y(), o->centre.z(), o->radius + margin};
  }
  return set;
}

}  // namespace wb::vision
