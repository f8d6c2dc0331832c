// SPDX-License-Identifier: Apache-2.0
#include "vision/CameraFile.hpp"

#include <stdexcept>

#include "util/SearchPath.hpp"

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/core/persistence.hpp>

namespace wb::vision {

namespace {
[[noreturn]] void fail(const std::string& path, const std::string& field, const std::string& why) {
  throw CameraFileError(path + ": " + (field.empty() ? "" : "field '" + field + "' ") + why);
}

cv::Mat matrix(const cv::FileStorage& fs, const std::string& path, const char* field) {
  const cv::FileNode n = fs[field];
  if (n.empty()) fail(path, field, "is missing");
  // OpenCV allocates rows x cols before it reads the data: an absurd size is refused first.
  if (!n.isMap() || !n["rows"].isInt() || !n["cols"].isInt())
    fail(path, field, "is not a matrix (want an opencv-matrix with whole-number rows and cols, dt, data)");
  {
    const long long rows = static_cast<int>(n["rows"]), cols = static_cast<int>(n["cols"]);
    if (rows < 1 || cols < 1 || rows * cols > 64)
      fail(path, field,
           "is " + std::to_string(rows) + "x" + std::to_string(cols) + "; a camera file's matrices hold at most 64 values");
  }
  cv::Mat m;
  try {
    n >> m;
  } catch (const cv::Exception&) {
    fail(path, field, "is not a matrix (want an opencv-matrix with rows, cols, dt, data)");
  }
  if (m.empty()) fail(path, field, "is not a matrix (want an opencv-matrix with rows, cols, dt, data)");
  m.convertTo(m, CV_64F);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c)
      if (!std::isfinite(m.at<double>(r, c))) fail(path, field, "has a value that is not a finite number");
  return m;
}

void expectSize(const cv::Mat& m, int rows, int cols, const std::string& path, const char* field) {
  if (m.rows != rows || m.cols != cols)
    fail(path, field,
         "must be " + std::to_string(rows) + "x" + std::to_string(cols) + " (is " + std::to_string(m.rows) + "x" +
             std::to_string(m.cols) + ")");
}

// OpenCV's FileStorage parsers recurse once per nesting level (a deeply nested file overflows
// the stack) and hold the whole file: both are bounded before it sees the file. A camera file
// is a few hundred bytes with three levels.
constexpr std::uintmax_t kMaxCameraFileBytes = 1u << 20;
constexpr int kMaxNesting = 32;

void checkShape(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) fail(path, "", "cannot be read (" + ec.message() + ")");
  if (size > kMaxCameraFileBytes)
    fail(path, "", "is " + std::to_string(size) + " bytes; a camera file is a few kB (at most " +
                       std::to_string(kMaxCameraFileBytes) + ")");
  std::ifstream in(path, std::ios::binary);
  int depth = 0, line = 1;
  char quote = 0;
  for (char ch; in.get(ch);) {
    if (ch == '\n') ++line;
    if (quote) {
      if (ch == quote) quote = 0;
      continue;
    }
    if (ch == '"' || ch == '\'') quote = ch;
    else if (ch == '[' || ch == '{') {
      if (++depth > kMaxNesting)
        fail(path, "", "line " + std::to_string(line) + ": nested more than " + std::to_string(kMaxNesting) + " levels deep");
    } else if ((ch == ']' || ch == '}') && depth > 0) {
      --depth;
    }
  }
}

int integer(const cv::FileStorage& fs, const std::string& path, const char* field) {
  const cv::FileNode n = fs[field];
  if (n.empty()) fail(path, field, "is missing");
  if (!n.isInt()) fail(path, field, "must be an integer number of pixels");
  const int v = static_cast<int>(n);
  if (v <= 0 || v > 100000) fail(path, field, "must be between 1 and 100000 px (is " + std::to_string(v) + ")");
  return v;
}
Camera readCamera(const std::string& path);
}  // namespace

Camera loadCamera(const std::string& path) {
  try {
    return readCamera(path);
  } catch (const CameraFileError&) {
    throw;
  } catch (const std::exception& e) {  // OpenCV's parser: cv::Exception, length_error, bad_alloc on absurd sizes
    fail(path, "", std::string("cannot be read as a camera file (") + e.what() + ")");
  }
}

namespace {
Camera readCamera(const std::string& path) {
  if (!std::filesystem::exists(path)) fail(path, "", "does not exist");
  checkShape(path);
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ)) fail(path, "", "cannot be read as OpenCV FileStorage (YAML or JSON)");
  } catch (const cv::Exception& e) {
    fail(path, "", std::string("is not valid YAML or JSON: ") + e.err);
  }
  Camera c;
  c.name = std::filesystem::path(path).stem().string();
  const cv::Mat K = matrix(fs, path, "camera_matrix");
  expectSize(K, 3, 3, path, "camera_matrix");
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c.K(r, k) = K.at<double>(r, k);
  if (!(c.K(0, 0) > 0) || !(c.K(1, 1) > 0)) fail(path, "camera_matrix", "needs focal lengths fx, fy > 0");
  if (c.K(1, 0) != 0 || c.K(2, 0) != 0 || c.K(2, 1) != 0 || c.K(2, 2) != 1)
    fail(path, "camera_matrix", "must be upper triangular with a 1 in the corner ([fx s cx; 0 fy cy; 0 0 1])");
  const cv::Mat d = matrix(fs, path, "distortion_coefficients");
  if (d.total() < 4) fail(path, "distortion_coefficients", "needs at least 4 values (k1 k2 p1 p2 [k3])");
  for (int i = 0; i < 5 && i < static_cast<int>(d.total()); ++i) c.dist[i] = d.at<double>(i);
  for (int i = 5; i < static_cast<int>(d.total()); ++i)
    if (d.at<double>(i) != 0)
      fail(path, "distortion_coefficients",
           "uses the rational or thin-prism model (values past k3), which the workbench does not");
  const cv::Mat R = matrix(fs, path, "rotation_matrix");
  expectSize(R, 3, 3, path, "rotation_matrix");
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c.R(r, k) = R.at<double>(r, k);
  const double orth = (c.R.transpose() * c.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth > 1e-6 || c.R.determinant() < 0)
    fail(path, "rotation_matrix", "is not a rotation (R^T R differs from I by " + std::to_string(orth) + ", or det R < 0)");
  const cv::Mat t = matrix(fs, path, "translation_vector");
  expectSize(t, 3, 1, path, "translation_vector");
  for (int r = 0; r < 3; ++r) c.t[r] = t.at<double>(r);
  c.width = integer(fs, path, "image_width");
  c.height = integer(fs, path, "image_height");
  return c;
}

}  // namespace

void saveCamera(const Camera& c, const std::string& path) {
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::WRITE)) fail(path, "", "cannot be written");
  } catch (const cv::Exception& e) {
    fail(path, "", std::string("cannot be written: ") + e.err);
  }
  cv::Mat K(3, 3, CV_64F), d(1, 5, CV_64F), R(3, 3, CV_64F), t(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) {
      K.at<double>(r, k) = c.K(r, k);
      R.at<double>(r, k) = c.R(r, k);
    }
    t.at<double>(r) = c.t[r];
  }
  for (int i = 0; i < 5; ++i) d.at<double>(i) = c.dist[i];
  fs << "camera_matrix" << K << "distortion_coefficients" << d << "rotation_matrix" << R << "translation_vector" << t
     << "image_width" << c.width << "image_height" << c.height;
}

std::vector<Camera> defaultRig() {
  // The RV-2F's workspace in front of it: centre 0.3 m out along x, 0.15 m up; cameras 1.2 m away.
  const Eigen::Vector3d centre(0.3, 0.0, 0.15);
  return {Camera::lookAt("above", centre + Eigen::Vector3d(0, 0, 1.2), centre, Eigen::Vector3d::UnitX(), 60, 320, 240),
          Camera::lookAt("behind", centre + Eigen::Vector3d(-1.2, 0, 0), centre, Eigen::Vector3d::UnitZ(), 60, 320, 240),
          Camera::lookAt("right", centre + Eigen::Vector3d(0, -1.2, 0), centre, Eigen::Vector3d::UnitZ(), 60, 320, 240)};
}

std::vector<Camera> loadDefaultRig() {
  std::vector<Camera> rig;
  for (const char* n : {"above", "behind", "right"}) {
    const std::string name = std::string("rv2f-") + n + ".yaml";
    const std::string file = util::findResource("WB_CAMERA_PATH", "cameras", name);
    if (file.empty()) throw std::runtime_error("camera file " + name + " not found in the data directories (WB_CAMERA_PATH)");
    rig.push_back(loadCamera(file));
  }
  return rig;
}

}  // namespace wb::vision
