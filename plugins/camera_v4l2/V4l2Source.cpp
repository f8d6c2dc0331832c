// SPDX-License-Identifier: Apache-2.0
#include "V4l2Source.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <cstdlib>
#include <filesystem>
#include <unistd.h>

namespace wb::plugins {

V4l2Source::V4l2Source(vision::SourceSpec spec) : spec_(std::move(spec)) {}

std::string V4l2Source::describe() const {
  std::string s = "v4l2 " + spec_.location;
  if (actualW_ > 0) s += " " + vision::SourceMode{actualW_, actualH_, actualFps_}.text();
  else s += " " + spec_.mode.text() + " (requested)";
  return s;
}

std::vector<std::string> V4l2Source::devices() {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("video", 0) == 0 && deviceIndex(e.path().string()) >= 0) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end(), [](const std::string& a, const std::string& b) { return deviceIndex(a) < deviceIndex(b); });
  return out;
}

int V4l2Source::deviceIndex(const std::string& location) {
  std::string digits = location;
  if (location.rfind("/dev/video", 0) == 0) digits = location.substr(10);
  if (digits.empty() || digits.size() > 3 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return -1;
  return std::stoi(digits);
}

bool V4l2Source::open(std::string& error) {
  close();
  const int index = deviceIndex(spec_.location);
  if (index < 0) {
    error = "v4l2 camera: '" + spec_.location + "' is not a capture device (want /dev/videoN or N)";
    return false;
  }
  const std::string path = "/dev/video" + std::to_string(index);
  // Ask the kernel first: OpenCV's own failure says neither "missing" nor "busy".
  const int fd = ::open(path.c_str(), O_RDWR | O_NONBLOCK);
  if (fd < 0) {
    const int e = errno;
    error = "v4l2 camera: " + path +
            (e == ENOENT   ? " does not exist (no camera attached?)"
             : e == EBUSY  ? " is busy (another program uses it)"
             : e == EACCES ? " cannot be opened: permission denied (add the user to group 'video')"
                           : std::string(" cannot be opened: ") + std::strerror(e));
    return false;
  }
  ::close(fd);
  // OpenCV's V4L2 back end waits this long (s) for a frame before read() fails; its default is 10.
  ::setenv("OPENCV_VIDEOIO_V4L_SELECT_TIMEOUT", "1", 0);
  if (!cap_.open(index, cv::CAP_V4L2) || !cap_.isOpened()) {
    error = "v4l2 camera: " + path + " did not start capturing (busy, or not a video capture device)";
    return false;
  }
  cap_.set(cv::CAP_PROP_FRAME_WIDTH, spec_.mode.width);
  cap_.set(cv::CAP_PROP_FRAME_HEIGHT, spec_.mode.height);
  cap_.set(cv::CAP_PROP_FPS, spec_.mode.fps);
  if (spec_.exposure >= 0) {
    cap_.set(cv::CAP_PROP_AUTO_EXPOSURE, 1);  // V4L2's manual mode
    cap_.set(cv::CAP_PROP_EXPOSURE, spec_.exposure);
  }
  actualW_ = static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_WIDTH));
  actualH_ = static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_HEIGHT));
  actualFps_ = cap_.get(cv::CAP_PROP_FPS);
  return true;
}

void V4l2Source::close() {
  if (cap_.isOpened()) cap_.release();
  actualW_ = actualH_ = 0;
}

bool V4l2Source::grab(cv::Mat& bgr, std::string& error) {
  if (!cap_.isOpened()) {
    error = "v4l2 camera " + spec_.location + ": not open";
    return false;
  }
  if (!cap_.read(bgr) || bgr.empty()) {
    error = "v4l2 camera " + spec_.location + ": no frame within 1 s (unplugged?)";
    return false;
  }
  return true;
}

}  // namespace wb::plugins
