// SPDX-License-Identifier: Apache-2.0
#pragma once
// The thesis's simplified scene pipeline for one camera (ch. 8):
//   1. table: its colour in HSV, the Canny contour of that mask, the hull's bounding lines;
//   2. robot: masked out using the arm's known pose (now and in the background);
//   3. moving objects: Scharr edges (horizontal and vertical, summed with weights 0.5) of the
//      frame against those of the background (or another background method), together with
//      a colour and brightness cue (a pixel whose colour, or whose brightness beyond the
//      camera's exposure, differs from the background's and is not shadow: a white ball's
//      dark side on a grey floor has almost no outline), kept over the table (inside the
//      workspace region when one is set: the table's volume as the calibrated camera sees it,
//      which also holds what stands on the table in a side view);
//   4. blobs: centroid and extent of each object in the image, without its shadow. A shadow
//      only darkens, by the same share in every channel (it changes brightness, not
//      chromaticity), and with one light by the same share everywhere: the most common such
//      share, with the penumbra round it. An object whose colour differs from what it hides
//      is measured on its recoloured pixels; a grey or white one on what is not shadow (a blob
//      that is all "shadow" - a shadow, or a grey object on a grey floor - is kept whole, and
//      the cameras' geometry decides). An object's shaded side at the shadow's share joins
//      its lit parts in one blob, and the blob's outline is searched for circles
//      (OutlineCircle): several are balls touching in this view, one blob each; one is the
//      blob where part of it is shadow or shade (a sphere's lit crescent). A blob at the
//      image border or next to the arm is marked partial.
// Every stage times itself.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "vision/Background.hpp"
#include "vision/OutlineCircle.hpp"

namespace wb::vision {

struct Blob {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  ///< px
  cv::Rect box;                                        ///< px
  double area = 0;                                     ///< px^2
  double radius = 0;                                   ///< px, sqrt(area / pi)
  cv::Vec3d meanBgr;                                   ///< the object's mean colour
  /// The blob touches the arm's mask or the image border: part of the object may be hidden,
  /// so its centroid is not trusted for triangulation (its extent still bounds the object).
  bool partial = false;
  /// The whole changed region (its shadow included) over `box` before the shadow was taken
  /// off: the silhouette that must hold the object (255 inside).
  cv::Mat silhouette;
  cv::Rect silhouetteBox;
  /// Centre and radius are the circle through the outline of the part measured (a sphere's
  /// lit crescent), not its centroid and area.
  bool outlineCircle = false;
  /// One of several balls found touching in one changed region (each its own circle).
  bool split = false;
};

struct PipelineOptions {
  // Table colour in OpenCV's HSV (H 0..180): green.
  cv::Scalar tableLow = cv::Scalar(35, 60, 40), tableHigh = cv::Scalar(90, 255, 255);
  double cannyLow = 50, cannyHigh = 150;
  BackgroundOptions background;  ///< the moving-object stage's method and thresholds
  int closeSize = 7;             ///< px, closing that turns an object's outline into its area
  double minArea = 25;           ///< px^2, smaller blobs are noise
  bool suppressShadows = true;
  /// A shadow darkens to between these shares of the background, with the three channels'
  /// ratios within shadowSpread (relative) of their mean.
  double shadowLow = 0.28, shadowHigh = 0.75, shadowSpread = 0.12;
  /// Grey levels of noise a channel's share may stray by on top of shadowSpread (the frame and
  /// the background smoothed over 3 x 3): a dark channel's share is noisy.
  double shadowNoise = 1.5;
  double shadowKeep = 0.3;  ///< a blob is measured without its shadow when this share of it is not shadow
  double shadowBand = 0.06;  ///< a shadow pixel's share lies this close to the frame's most common one
  /// The most common share is where the most candidates (minArea at least) lie within this of
  /// it (a small ball's shadow spreads over +-0.02 by noise and its penumbra).
  double shadowPeak = 0.018;
  int penumbraWidth = 3;       ///< px the shadow grows into darkened, uncoloured pixels next to it
  double penumbraHigh = 0.98;  ///< up to this share of the background
  /// With the shadow test: an object's shaded side joins its lit parts in one blob, and a
  /// blob measured on part of it is the circle through that part's outline (OutlineCircle).
  bool ownShade = true;
  bool outlineCircle = true;
  /// Balls touching in one blob are split, one blob each, when each circle is at least
  /// splitRadius px and less than shadowLikeCircle of it is shadow-like (else it is the
  /// object's untaken shadow).
  double splitRadius = 6.0;
  double shadowLikeCircle = 0.6;
  /// With the shadow test: a pixel also changed when its colour, or its brightness by more than
  /// colourBand (relative, after the exposure), differs from the background's, and it is not
  /// shadow.
  bool colourCue = true;
  double colourBand = 0.12;
};

struct StageTimes {
  /// s: table; arm mask; the background method (edges and their difference for scharr-diff);
  /// the change kept over the workspace and closed; the shadow test; blobs.
  double table = 0, mask = 0, edges = 0, difference = 0, shadows = 0, blobs = 0;
  double total() const { return table + mask + edges + difference + shadows + blobs; }
};

class ScenePipeline {
 public:
  explicit ScenePipeline(PipelineOptions opt = {});
  /// Where objects may be (255); empty: the table's hull as found in the image.
  void setWorkspace(const cv::Mat& region) { workspace_ = region.clone(); }
  /// The empty scene and where the arm was in it (255 = arm, may be empty).
  void setBackground(const cv::Mat& bgr, const cv::Mat& armMask = {});
  bool hasBackground() const { return background_.ready(); }
  /// The objects in `bgr` (same size as the background); armMask: where the arm is now.
  std::vector<Blob> process(const cv::Mat& bgr, const cv::Mat& armMask = {});

  const StageTimes& times() const { return times_; }
  const cv::Mat& tableRegion() const { return tableRegion_; }               ///< 255 inside the table's hull
  const std::vector<cv::Vec4i>& tableLines() const { return tableLines_; }  ///< hull edges (x1 y1 x2 y2)
  const cv::Mat& changeMask() const { return change_; }                     ///< the objects, before blobs
  const cv::Mat& shadowMask() const { return shadow_; }                     ///< 255: darkened, not recoloured

  /// Scharr edge magnitude 0.5 |dI/dx| + 0.5 |dI/dy| of a BGR image (8 bit, the largest channel).
  static cv::Mat scharrEdges(const cv::Mat& bgr) { return BackgroundModel::scharrEdges(bgr); }

 private:
  void findTable(const cv::Mat& bgr);

  PipelineOptions opt_;
  BackgroundModel background_;
  struct Buffers {  // kept between frames: same size and type, no allocation (a blob's silhouette is its own)
    cv::Mat hsv, colour, canny, ignore, filled, labels, stats, centroids, mine, near, lit;
    cv::Mat frameF, ratio, ch[3], mean, spread, noisy, dev, dev8, grey, greyShadow, notShadow, recoloured, litRoi, fitRoi, measured, own, shadowOutline, object, candidate;
  } buf_;
  /// Shadows with their penumbra, the exposure, and the colour and brightness cue.
  void findShading(const cv::Mat& bgr);
  /// The share of circle k's pixels in the region (over box) that are shadow candidates.
  double shadowLike(const Circle& k, const cv::Rect& box, const cv::Mat& region) const;

  OutlineCircle circle_;
  const std::vector<Circle> noCircles_;
  std::vector<Circle> kept_;
  cv::Mat bgArm_, tableRegion_, change_, workspace_, shadow_, backgroundF_, noiseShare_[3], square3_, square5_;
  std::vector<cv::Vec4i> tableLines_;
  StageTimes times_;
};

class Camera;
/// The image region of a box on the table: x, y within centre -+ half sizes, z from the
/// table's surface up to `height` [m], as camera c sees it (255 inside).
cv::Mat workspaceRegion(const Camera& c, const Eigen::Vector3d& tableCentre, double halfX, double halfY, double height);

}  // namespace wb::vision
