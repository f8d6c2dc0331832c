// SPDX-License-Identifier: Apache-2.0
#pragma once
// Fusion of the cameras' blobs into obstacles in the world, by consistency rather than camera
// order. Every pair of blobs from two cameras whose colours agree and whose viewing rays pass
// within a gate (scaled with the blob's size in the world: a partly seen 4 cm sphere's
// centroid ray can honestly miss another's by a few cm) is a hypothesis. For each, every
// camera offers the blobs whose rays pass within the gate of it; every subset of two or more
// cameras is triangulated, and the subset kept is the one with the most whole blobs, then the
// most blobs, whose reprojection error stays within bounds (the lowest error among equals).
// The best groups are taken first, each blob once; then every group that holds its own pair,
// where it lies apart from the objects found (two balls do not overlap): two balls of one
// colour on one epipolar line, or one hidden behind the other in a view, give all their pairs
// the same best group, and the second ball is its own pair's group. Partial blobs (touching the arm or the image
// border) take no part in the centroid when two whole ones are there, nor, with two others
// left, a whole blob whose extent at the point is much larger than the others' median radius (it
// holds another object, or a shadow that was not taken off). The cameras used are
// reported, and for each other camera why it was left out. Each group is triangulated
// (pairwise midpoints and DLT); its radius is that of the largest sphere every whole view's
// silhouette holds (SilhouetteSphere), when that agrees with the blobs' extents, else the
// smallest of their extents in the world. Colours agree by chromaticity, with a loose
// brightness ratio: the lit and the dark side of one ball differ in brightness, not colour.
// An object that only one camera sees whole, the others' blobs holding it merged with another
// object, is found from that blob and the merged blobs' silhouettes, which hold it too. With
// a single merged view, its depth rests on that view alone: a second object on the same
// epipolar line there can mislead it.
// An object that fewer than two cameras see now (occluded by the arm) keeps its last fused
// position for holdTime and is marked stale; after that it is dropped.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "world/ObstacleFeed.hpp"
#include "vision/Camera.hpp"
#include "vision/ScenePipeline.hpp"

namespace wb::vision {

struct CameraBlobs {
  const Camera* camera = nullptr;
  std::vector<Blob> blobs;
  int index = -1;  ///< the camera's number in the rig (reported in FusedObject::views); -1: its place here
};

struct FusedObject {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< m (pairwise-midpoint estimate; a merged one's: the silhouettes' sphere)
  Eigen::Vector3d dlt = Eigen::Vector3d::Zero();     ///< m (least-squares estimate)
  /// m: the largest sphere every whole silhouette holds (SilhouetteSphere), when it agrees
  /// with the blobs' extents; else the smallest whole extent at the centre's depth.
  double radius = 0;
  bool silhouetteRadius = false;  ///< the radius is the silhouettes' sphere's
  /// Seen whole by one camera only, the others' blobs holding it together with another
  /// object: centre and radius are the silhouettes' sphere, `reprojection` its distance from
  /// the whole blob's centroid [px].
  bool merged = false;
  double stamp = 0;                                  ///< s, when it was last seen by two or more cameras
  int cameras = 0;                                   ///< how many saw it then
  double confidence = 0;                             ///< cameras / cameras in the rig, 0 when stale
  double gap = 0;                                    ///< largest ray gap of its group [m]
  double reprojection = 0;                           ///< RMS reprojection error of `centre` [px]
  double dltReprojection = 0;                        ///< the same for `dlt` [px]
  std::vector<int> views;                            ///< the cameras that saw it (CameraBlobs::index), ascending
  struct LeftOut {
    int camera = -1;  ///< CameraBlobs::index
    std::string why;  ///< "no blob of its colour near the rays", "its blob would raise the reprojection to 7.1 px", ...
  };
  std::vector<LeftOut> leftOut;  ///< the other cameras of the rig, and why
  bool stale = false;
};

struct FusionOptions {
  double maxGap = 0.02;          ///< m, rays of one object pass closer than this (at least)
  double gapScale = 0.75;        ///< the gate is also this share of the blob's radius in the world
  double maxReprojection = 3.0;  ///< px, a group stays within this (at least)
  double reprojectionScale = 0.3;  ///< the bound is also this share of the blobs' mean radius [px]
  /// A group's blobs agree in chromaticity (B, G, R over their sum) within this (a ball's
  /// shaded view, its rim blurred into the table, drifts by 0.1; red and blue lie 0.6 apart,
  /// a grey and a pale red 0.2), and in
  /// brightness within brightnessRatio (shading makes one ball's lit and dark sides differ by
  /// that much, not its colour); < 0: colour not used.
  double colourTolerance = 0.12;
  double brightnessRatio = 3.0;
  double holdTime = 0.5;         ///< s an unseen object is kept (stale)
  /// The table's surface [m]: an object whose centre is less than half its radius above it is
  /// flat (a shadow, a mark) and no obstacle. NaN: no such test.
  double floorZ = 0.0;
  /// The silhouettes' sphere gives the radius when within this share of the extents'.
  double silhouetteAgreement = 0.25;
  /// A blob holds more than one object when half its larger side is this many times the
  /// object's radius.
  double mergedExtent = 1.3;
  double matchDistance = 0.08;   ///< m, the same object from one update to the next
  /// A pair's own group, taken after the best groups, stands only this share of the two
  /// radii's sum away from every object found (two balls do not overlap); <= 0: not taken.
  double apart = 0.6;
};

class Fusion {
 public:
  explicit Fusion(FusionOptions opt = {});
  /// One fusion round at time `now` [s]; returns the objects (fresh and stale).
  const std::vector<FusedObject>& update(const std::vector<CameraBlobs>& views, double now);
  const std::vector<FusedObject>& objects() const { return objects_; }

 private:
  FusionOptions opt_;
  std::vector<FusedObject> objects_;
};

/// The fused objects as the NMPC's spheres (stale ones too: better avoided than forgotten),
/// radii grown by `margin` [m]; at most ObstacleSet::kMax, the most confident first.
world::ObstacleSet toObstacleSet(const std::vector<FusedObject>& objects, double stamp, double margin = 0.01);

}  // namespace wb::vision
