// SPDX-License-Identifier: Apache-2.0
#pragma once
// A USB camera through OpenCV's V4L2 back end: /dev/videoN (or its index), the requested
// mode (the thesis's 320x240 @ 50 fps or 160x120 @ 100 fps), exposure where the driver
// offers it. A missing or busy device is a sentence, and reads time out instead of hanging.
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "vision/CameraSource.hpp"

namespace wb::plugins {

class V4l2Source : public vision::CameraSource {
 public:
  explicit V4l2Source(vision::SourceSpec spec);
  std::string describe() const override;
  bool open(std::string& error) override;
  bool grab(cv::Mat& bgr, std::string& error) override;
  void close() override;
  /// The capture devices present (/dev/video*), in order.
  static std::vector<std::string> devices();
  /// "/dev/video2" or "2" -> 2; -1 if neither.
  static int deviceIndex(const std::string& location);

 private:
  vision::SourceSpec spec_;
  cv::VideoCapture cap_;
  int actualW_ = 0, actualH_ = 0;
  double actualFps_ = 0;
};

}  // namespace wb::plugins
