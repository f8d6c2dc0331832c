// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where a camera's images come from: a USB camera (V4L2), a recorded video or image
// sequence, or the synthetic scene. Sources are created by camera plugins
// (plugins/camera_<kind>/) from a SourceSpec; a camera worker thread pulls frames from one.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "vision/Camera.hpp"
#include "vision/SyntheticScene.hpp"

namespace wb::model {
struct RobotModel;
}

namespace wb::vision {

/// The thesis's two camera modes (ch. 8); a source may offer others.
struct SourceMode {
  int width = 320, height = 240;
  double fps = 50;
  static SourceMode qvga50() { return {320, 240, 50}; }
  static SourceMode qqvga100() { return {160, 120, 100}; }
  /// "320x240@50" -> mode; false (and `out` unchanged) when malformed.
  static bool parse(const std::string& text, SourceMode& out);
  std::string text() const;
};

/// What the synthetic sources of one rig share: the obstacles in the cell and the arm's
/// pose. Written by the GUI (or a test), read by every synthetic camera thread.
class SharedScene {
 public:
  void setPose(const Eigen::VectorXd& q) {
    std::lock_guard<std::mutex> l(m_);
    q_ = q;
  }
  void setObstacles(std::vector<SceneSphere> spheres, std::vector<SceneBox> boxes = {}) {
    std::lock_guard<std::mutex> l(m_);
    spheres_ = std::move(spheres);
    boxes_ = std::move(boxes);
  }
  Eigen::VectorXd pose() const {
    std::lock_guard<std::mutex> l(m_);
    return q_;
  }
  void copyObstacles(std::vector<SceneSphere>& s, std::vector<SceneBox>& b) const {
    std::lock_guard<std::mutex> l(m_);
    s = spheres_;
    b = boxes_;
  }

 private:
  mutable std::mutex m_;
  Eigen::VectorXd q_;
  std::vector<SceneSphere> spheres_;
  std::vector<SceneBox> boxes_;
};

struct SourceSpec {
  std::string kind;      ///< "synthetic", "v4l2", "file"
  std::string location;  ///< v4l2: /dev/videoN or an index; file: a video file or an image directory
  SourceMode mode;
  bool loop = true;      ///< file: start again at the end
  double exposure = -1;  ///< v4l2: OpenCV's CAP_PROP_EXPOSURE where supported; < 0: automatic
  // Synthetic: what to render and through which calibrated camera.
  const model::RobotModel* robot = nullptr;
  std::shared_ptr<const SharedScene> scene;
  Camera camera;
  SceneOptions sceneOptions;
  unsigned seed = 1;
};

class CameraSource {
 public:
  virtual ~CameraSource() = default;
  /// "synthetic", "v4l2 /dev/video0 320x240@50", ... for the panel.
  virtual std::string describe() const = 0;
  /// Start delivering; false and a sentence in `error` when it cannot (a missing or busy
  /// device, an unreadable file). Never hangs.
  [[nodiscard]] virtual bool open(std::string& error) = 0;
  /// The next frame (BGR, 8 bit), pacing itself to the source's rate; false and a sentence
  /// in `error` at the end of a file that does not loop, or when the device fails.
  [[nodiscard]] virtual bool grab(cv::Mat& bgr, std::string& error) = 0;
  /// The empty scene, when the source knows it (synthetic); otherwise false and the camera
  /// takes its first frame as the background.
  virtual bool background(cv::Mat& /*bgr*/) { return false; }
  virtual void close() {}
};

}  // namespace wb::vision
