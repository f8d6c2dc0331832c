// SPDX-License-Identifier: Apache-2.0
#pragma once
// Calibration of the cell's cameras. Intrinsics from views of a chessboard (OpenCV's corner
// finder, sub-pixel refinement and calibrateCamera); extrinsics from predefined reference
// points on the table with known world coordinates and their image points (solvePnP), as
// the thesis places its cameras in one world frame. Synthetic chessboard views for tests
// and demos.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "vision/Camera.hpp"

namespace wb::vision {

struct Chessboard {
  int cols = 9, rows = 6;  ///< inner corners
  double square = 0.025;   ///< m
  /// "9x6" -> board; false if malformed (each at least 2).
  static bool parse(const std::string& text, Chessboard& out);
  /// The inner corners in the board's frame (z = 0), row by row.
  std::vector<cv::Point3f> corners() const;
};

struct CalibrationResult {
  Camera camera;                            ///< K and distortion; R = I, t = 0
  double rms = 0;                           ///< px, OpenCV's reprojection RMS over every used corner
  std::vector<std::string> used, rejected;  ///< images with and without a board found
};

/// Calibrate from image files. Throws CameraFileError naming what is wrong (no images, the
/// board found in fewer than three, images of different sizes).
CalibrationResult calibrateFromImages(const std::vector<std::string>& files, const Chessboard& board);

/// A view of a chessboard lying in the plane z = 0 of the world, white margin of one square,
/// rendered through `c` (its pose puts the board in view), grey background.
cv::Mat renderChessboard(const Camera& c, const Chessboard& board);

/// n cameras with the intrinsics of `c` looking at the board from around it, tilted 14 to
/// 34 deg and turned, the board filling about 60 % of the width: views a calibration
/// can use (it needs depth and rotation).
std::vector<Camera> boardViewCameras(const Camera& c, const Chessboard& board, int n);

/// A camera's pose from reference points: world coordinates [m] and their pixels. Keeps K
/// and the distortion of `c`. Throws CameraFileError with fewer than four points or when
/// solvePnP fails. `rms` receives the reprojection RMS [px].
Camera locateCamera(const Camera& c, const std::vector<Eigen::Vector3d>& world, const std::vector<Eigen::Vector2d>& pixels,
                    double* rms = nullptr);

/// The cell's predefined reference points: the table's four corners and the midpoints of
/// its edges (z = 0), in the default scene's world frame [m].
std::vector<Eigen::Vector3d> tableReferencePoints();

}  // namespace wb::vision
