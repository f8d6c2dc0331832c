// SPDX-License-Identifier: Apache-2.0
#include "vision/Calibration.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "vision/SyntheticScene.hpp"

namespace wb::vision {

bool Chessboard::parse(const std::string& text, Chessboard& out) {
  std::istringstream in(text);
  int c = 0, r = 0;
  char x = 0;
  if (!(in >> c >> x >> r) || x != 'x' || !in.eof() || c < 2 || r < 2 || c > 50 || r > 50) return false;
  out.cols = c;
  out.rows = r;
  return true;
}

std::vector<cv::Point3f> Chessboard::corners() const {
  std::vector<cv::Point3f> p;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) p.emplace_back(static_cast<float>(c * square), static_cast<float>(r * square), 0.f);
  return p;
}

CalibrationResult calibrateFromImages(const std::vector<std::string>& files, const Chessboard& board) {
  if (files.empty()) throw CameraFileError("calibration: no images given");
  CalibrationResult res;
  std::vector<std::vector<cv::Point2f>> imagePoints;
  std::vector<std::vector<cv::Point3f>> objectPoints;
  cv::Size size;
  const cv::Size pattern(board.cols, board.rows);
  for (const auto& f : files) {
    const cv::Mat img = cv::imread(f, cv::IMREAD_GRAYSCALE);
    if (img.empty()) throw CameraFileError(f + ": cannot be read as an image");
    if (size.empty()) size = img.size();
    else if (img.size() != size)
      throw CameraFileError(f + ": is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) + ", the first image " +
                            std::to_string(size.width) + "x" + std::to_string(size.height));
    std::vector<cv::Point2f> corners;
    if (!cv::findChessboardCorners(img, pattern, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
      res.rejected.push_back(f);
      continue;
    }
    cv::cornerSubPix(img, corners, cv::Size(5, 5), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 1e-3));
    imagePoints.push_back(corners);
    objectPoints.push_back(board.corners());
    res.used.push_back(f);
  }
  if (imagePoints.size() < 3)
    throw CameraFileError("calibration: the " + std::to_string(board.cols) + "x" + std::to_string(board.rows) +
                          " board was found in " + std::to_string(imagePoints.size()) + " of " + std::to_string(files.size()) +
                          " images; at least 3 are needed");
  cv::Mat K, dist;
  std::vector<cv::Mat> rv, tv;
  res.rms = cv::calibrateCamera(objectPoints, imagePoints, size, K, dist, rv, tv, cv::CALIB_FIX_K3);
  Camera& c = res.camera;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c.K(r, k) = K.at<double>(r, k);
  for (int i = 0; i < 5 && i < static_cast<int>(dist.total()); ++i) c.dist(i) = dist.at<double>(i);
  c.width = size.width;
  c.height = size.height;
  return res;
}

std::vector<Camera> boardViewCameras(const Camera& c, const Chessboard& board, int n) {
  const Eigen::Vector3d centre((board.cols - 1) * board.square / 2, (board.rows - 1) * board.square / 2, 0);
  const double distance = 1.6 * (std::max(board.cols, board.rows) + 1) * board.square * c.K(0, 0) / c.width;
  std::vector<Camera> views;
  for (int k = 0; k < n; ++k) {
    const double az = 2 * M_PI * k / n, tilt = 0.25 + 0.35 * ((k % 3) / 2.0);
    const Eigen::Vector3d eye = centre + distance * Eigen::Vector3d(std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az),
                                                                    std::cos(tilt));
    const Eigen::Vector3d up = Eigen::AngleAxisd(0.3 * k, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitY();
    Camera v = Camera::lookAt(c.name, eye, centre, up, 60, c.width, c.height);
    v.K = c.K;
    v.dist = c.dist;
    views.push_back(v);
  }
  return views;
}

cv::Mat renderChessboard(const Camera& c, const Chessboard& board) {
  // Supersampled: each image pixel takes the board's colour at 2 x 2 sub-pixel rays.
  cv::Mat img(c.height, c.width, CV_8UC1, cv::Scalar(90));
  const double s = board.square;
  const Eigen::Vector3d centre = c.centre();
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      int sum = 0, n = 0;
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          const Ray r = c.ray(Eigen::Vector2d(u + (a + 0.5) / 2.0, v + (b + 0.5) / 2.0));
          if (std::abs(r.dir.z()) < 1e-9) continue;
          const double lambda = -centre.z() / r.dir.z();
          if (lambda <= 0) continue;
          const Eigen::Vector3d p = centre + lambda * r.dir;
          const double x = p.x() / s, y = p.y() / s;  // in squares; inner corners at 0..cols-1
          if (x < -2 || y < -2 || x > board.cols + 1 || y > board.rows + 1) continue;
          const bool inside = x >= -1 && y >= -1 && x < board.cols && y < board.rows;
          const bool dark = inside && ((static_cast<int>(std::floor(x)) + static_cast<int>(std::floor(y))) & 1) == 0;
          sum += dark ? 20 : 235;
          ++n;
        }
      if (n > 0) img.at<uchar>(v, u) = static_cast<uchar>((sum + (4 - n) * 90) / 4);
    }
  cv::Mat bgr;
  cv::cvtColor(img, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

Camera locateCamera(const Camera& c, const std::vector<Eigen::Vector3d>& world, const std::vector<Eigen::Vector2d>& pixels,
                    double* rms) {
  if (world.size() != pixels.size())
    throw CameraFileError("reference points: " + std::to_string(world.size()) + " world points but " +
                          std::to_string(pixels.size()) + " image points");
  if (world.size() < 4)
    throw CameraFileError("reference points: a camera's pose needs at least 4, got " + std::to_string(world.size()));
  std::vector<cv::Point3d> W;
  std::vector<cv::Point2d> P;
  for (std::size_t i = 0; i < world.size(); ++i) {
    W.emplace_back(world[i].x(), world[i].y(), world[i].z());
    P.emplace_back(pixels[i].x(), pixels[i].y());
  }
  cv::Mat K(3, 3, CV_64F), dist(1, 5, CV_64F), rvec, tvec;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) K.at<double>(r, k) = c.K(r, k);
  for (int i = 0; i < 5; ++i) dist.at<double>(i) = c.dist(i);
  const int method = W.size() >= 6 ? cv::SOLVEPNP_ITERATIVE : cv::SOLVEPNP_SQPNP;
  if (!cv::solvePnP(W, P, K, dist, rvec, tvec, false, method))
    throw CameraFileError("reference points: no camera pose fits them (collinear or mismatched points?)");
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Camera out = c;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) out.R(r, k) = R.at<double>(r, k);
    out.t(r) = tvec.at<double>(r);
  }
  if (rms) {
    double sum = 0;
    for (std::size_t i = 0; i < world.size(); ++i) {
      Eigen::Vector2d px;
      sum += out.project(world[i], px) ? (px - pixels[i]).squaredNorm() : 1e6;
    }
    *rms = std::sqrt(sum / static_cast<double>(world.size()));
  }
  return out;
}

std::vector<Eigen::Vector3d> tableReferencePoints() {
  const SceneOptions o;
  std::vector<Eigen::Vector3d> p;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      if (i != 0 || j != 0) p.push_back(o.tableCentre + Eigen::Vector3d(i * o.tableHalfX, j * o.tableHalfY, 0));
  return p;
}

}  // namespace wb::vision
