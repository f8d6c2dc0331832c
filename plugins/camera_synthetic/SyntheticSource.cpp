// SPDX-License-Identifier: Apache-2.0
#include "SyntheticSource.hpp"

#include <thread>

#include "model/RobotModel.hpp"
#include "vision/CameraWorker.hpp"

namespace wb::plugins {

SyntheticSource::SyntheticSource(vision::SourceSpec spec) : spec_(std::move(spec)) {}

std::string SyntheticSource::describe() const { return "synthetic " + spec_.camera.name + " " + spec_.mode.text(); }

bool SyntheticSource::open(std::string& error) {
  if (!spec_.robot) {
    error = "synthetic camera " + spec_.camera.name + ": no robot model to render";
    return false;
  }
  if (!(spec_.mode.fps > 0 && spec_.mode.fps <= 1000)) {
    error = "synthetic camera " + spec_.camera.name + ": " + std::to_string(spec_.mode.fps) +
            " fps is not a rate between 0 and 1000";
    return false;
  }
  if (!vision::scaleCamera(spec_.camera, spec_.mode.width, spec_.mode.height, camera_)) {
    error = "synthetic camera " + spec_.camera.name + ": mode " + spec_.mode.text() + " has another aspect ratio than its " +
            std::to_string(spec_.camera.width) + "x" + std::to_string(spec_.camera.height) + " calibration";
    return false;
  }
  scene_.emplace(*spec_.robot, spec_.sceneOptions, spec_.seed);
  next_ = std::chrono::steady_clock::now();
  return true;
}

void SyntheticSource::sync() {
  if (!spec_.scene) return;
  const Eigen::VectorXd q = spec_.scene->pose();
  if (q.size() > 0) scene_->setPose(q);
  spec_.scene->copyObstacles(scene_->spheres(), scene_->boxes());
}

bool SyntheticSource::grab(cv::Mat& bgr, std::string& error) {
  if (!scene_) {
    error = "synthetic camera " + spec_.camera.name + ": not open";
    return false;
  }
  // Paced like a camera: one frame per period on an absolute schedule.
  next_ += std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1.0 / spec_.mode.fps));
  const auto now = std::chrono::steady_clock::now();
  if (next_ > now) std::this_thread::sleep_until(next_);
  else next_ = now;  // fell behind: do not try to catch up with a burst
  sync();
  bgr = scene_->render(camera_);
  return true;
}

bool SyntheticSource::background(cv::Mat& bgr) {
  if (!scene_) return false;
  sync();
  std::vector<vision::SceneSphere> s;
  std::vector<vision::SceneBox> b;
  std::swap(s, scene_->spheres());
  std::swap(b, scene_->boxes());
  bgr = scene_->render(camera_);  // the cell without its obstacles
  std::swap(s, scene_->spheres());
  std::swap(b, scene_->boxes());
  return true;
}

}  // namespace wb::plugins
