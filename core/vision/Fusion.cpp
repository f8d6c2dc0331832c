// SPDX-License-Identifier: Apache-2.0
#include "vision/Fusion.hpp"

#include <algorithm>
#include <cmath>

#include "vision/Triangulation.hpp"

namespace wb::vision {

namespace {
struct Member {
  std::size_t view, blob;
};

double colourDistance(const Blob& a, const Blob& b) { return cv::norm(a.meanBgr - b.meanBgr); }

FusedObject fuse(const std::vector<CameraBlobs>& views, const std::vector<Member>& group, const Triangulation& t, double now) {
  FusedObject o;
  o.centre = t.midpoint;
  o.dlt = t.dlt;
  o.gap = t.largestGap;
  o.reprojection = t.midpointReprojection;
  o.dltReprojection = t.dltReprojection;
  for (const auto& m : group) o.views.push_back(views[m.view].index >= 0 ? views[m.view].index : static_cast<int>(m.view));
  std::sort(o.views.begin(), o.views.end());
  o.cameras = static_cast<int>(group.size());
  o.confidence = static_cast<double>(group.size()) / static_cast<double>(views.size());
  o.stamp = now;
  double r = 0;
  for (const auto& m : group) {
    const Camera& c = *views[m.view].camera;
    const double depth = (c.R * t.midpoint + c.t).z();
    r += views[m.view].blobs[m.blob].radius * depth / c.K(0, 0);
  }
  o.radius = r / static_cast<double>(group.size());
  return o;
}
}  // namespace

Fusion::Fusion(FusionOptions opt) : opt_(opt) {}

const std::vector<FusedObject>& Fusion::update(const std::vector<CameraBlobs>& views, double now) {
  // Candidate pairs between cameras whose rays nearly meet, best first.
  struct Pair {
    Member a, b;
    double gap;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < views.size(); ++i)
    for (std::size_t j = i + 1; j < views.size(); ++j)
      for (std::size_t a = 0; a < views[i].blobs.size(); ++a)
        for (std::size_t b = 0; b < views[j].blobs.size(); ++b) {
          const Blob &ba = views[i].blobs[a], &bb = views[j].blobs[b];
          if (opt_.colourTolerance >= 0 && colourDistance(ba, bb) > opt_.colourTolerance) continue;
          const auto m = midpoint(views[i].camera->ray(ba.centroid), views[j].camera->ray(bb.centroid));
          if (m && m->gap < opt_.maxGap) pairs.push_back({{i, a}, {j, b}, m->gap});
        }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.gap < y.gap; });

  std::vector<std::vector<bool>> used(views.size());
  for (std::size_t i = 0; i < views.size(); ++i) used[i].assign(views[i].blobs.size(), false);
  auto observations = [&](const std::vector<Member>& g) {
    std::vector<Observation> obs;
    obs.reserve(g.size());
    for (const auto& m : g) obs.push_back({views[m.view].camera, views[m.view].blobs[m.blob].centroid});
    return obs;
  };
  std::vector<FusedObject> fresh;
  for (const auto& p : pairs) {
    if (used[p.a.view][p.a.blob] || used[p.b.view][p.b.blob]) continue;
    std::vector<Member> group{p.a, p.b};
    auto t = triangulate(observations(group));
    if (!t) continue;
    // Grow: from every other camera the blob that keeps the reprojection error lowest.
    for (std::size_t k = 0; k < views.size(); ++k) {
      if (k == p.a.view || k == p.b.view) continue;
      double best = opt_.maxReprojection;
      std::optional<Triangulation> bestT;
      std::size_t bestBlob = 0;
      for (std::size_t c = 0; c < views[k].blobs.size(); ++c) {
        if (used[k][c]) continue;
        const Blob& blob = views[k].blobs[c];
        if (opt_.colourTolerance >= 0 && colourDistance(blob, views[p.a.view].blobs[p.a.blob]) > opt_.colourTolerance) continue;
        auto g = group;
        g.push_back({k, c});
        const auto tt = triangulate(observations(g));
        if (tt && tt->midpointReprojection < best) {
          best = tt->midpointReprojection;
          bestT = tt;
          bestBlob = c;
        }
      }
      if (bestT) {
        group.push_back({k, bestBlob});
        t = bestT;
      }
    }
    if (t->midpointReprojection > opt_.maxReprojection) continue;
    for (const auto& m : group) used[m.view][m.blob] = true;
    fresh.push_back(fuse(views, group, *t, now));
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
