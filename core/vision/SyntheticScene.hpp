// SPDX-License-Identifier: Apache-2.0
#pragma once
// What a calibrated camera would see of the workbench's cell: a grey floor, a table (green by
// default, any colour, or none), the arm in its pose (links as thick orange bars between its
// joint frames, from the robot model), and obstacles (spheres and axis-aligned boxes) in their
// colours; optionally lit (SceneLighting: shaded spheres with a highlight, shaded box faces,
// shadows of everything on the table and floor), slightly blurred, with pixel noise and an
// exposure gain that may drift from frame to frame. Deterministic for a given seed. The
// default camera source when no camera is present, and the truth for the pipeline's tests.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "kinematics/KinematicsWorkspace.hpp"
#include "model/RobotModel.hpp"
#include "vision/Camera.hpp"
#include "vision/SceneLighting.hpp"

namespace wb::vision {

struct SceneSphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< m
  double radius = 0.04;                              ///< m
  cv::Scalar colour = cv::Scalar(200, 60, 40);       ///< BGR
};

struct SceneBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), halfSize = Eigen::Vector3d::Constant(0.03);  ///< m
  cv::Scalar colour = cv::Scalar(40, 60, 200);
};

struct SceneOptions {
  /// The table top: centre and half sizes in x and y, height of its surface [m].
  Eigen::Vector3d tableCentre = Eigen::Vector3d(0.3, 0.0, 0.0);
  double tableHalfX = 0.45, tableHalfY = 0.45;
  cv::Scalar tableColour = cv::Scalar(70, 150, 60);  ///< BGR: green
  cv::Scalar floorColour = cv::Scalar(110, 110, 110);
  cv::Scalar armColour = cv::Scalar(30, 140, 235);  ///< orange
  double linkRadius = 0.03;                         ///< m, drawn thickness of the links
  double noise = 0.0;                               ///< std dev of Gaussian pixel noise [grey levels]
  double gain = 1.0;                                ///< lighting: every pixel times this
  bool table = true;                                ///< false: the floor only
  /// Grey levels (std dev) of the table's grain: a fixed pattern on the table top, 2 cm
  /// grains stretched along x, the same for every camera and seed (0: a plain table).
  double tableTexture = 0.0;
  Lighting lighting;                                ///< off by default: flat colours
  double blur = 0.0;                                ///< px, Gaussian sigma of the lens's softness (0: none)
  /// Auto-exposure that drifts: frame k's gain is gain (1 + gainDrift sin(0.9 k)), k counted
  /// per render() call.
  double gainDrift = 0.0;
};

/// The cell the workbench's synthetic cameras show: lit from one side and above, with shading,
/// highlights and shadows, a table with a grain (6 grey levels), sensor noise (2 grey levels),
/// a slightly soft lens and an auto-exposure that drifts by 3 %: what the pipeline meets in a
/// lab, not flat colours.
SceneOptions litCell();

class SyntheticScene {
 public:
  SyntheticScene(const model::RobotModel& m, SceneOptions opt = {}, unsigned seed = 1);
  void setPose(const Eigen::VectorXd& q);
  std::vector<SceneSphere>& spheres() { return spheres_; }
  std::vector<SceneBox>& boxes() { return boxes_; }
  SceneOptions& options() { return opt_; }

  /// The image camera `c` would take (c.width x c.height, BGR).
  cv::Mat render(const Camera& c);
  /// Where the arm covers the image (255), dilated by `marginPx`: the pipeline masks this out.
  cv::Mat armMask(const Camera& c, int marginPx = 4) const;

 private:
  void drawArm(const Camera& c, cv::Mat& img, const cv::Scalar& colour, int extraPx) const;
  void addGrain(const Camera& c, cv::Mat& img, double plane);

  const model::RobotModel& m_;
  SceneOptions opt_;
  cv::RNG rng_;  // OpenCV's: fills a frame of Gaussian noise in a fraction of a millisecond
  long frame_ = 0;
  mutable kinematics::KinematicsWorkspace ws_;
  Eigen::VectorXd q_;
  std::vector<SceneSphere> spheres_;
  std::vector<SceneBox> boxes_;
  cv::Mat grain_;  // the table's grain over its top, unit std dev (CV_32F), made on first use
  struct GrainView {  // the grain as one camera sees it: added (up) and taken (down) levels
    Eigen::Matrix3d K, R;
    Eigen::Vector3d t;
    Eigen::Matrix<double, 5, 1> dist;
    double amplitude;
    Eigen::Vector3d centre;
    double halfX, halfY;
    cv::Mat up, down;
  };
  std::vector<GrainView> grainViews_;
};

}  // namespace wb::vision
