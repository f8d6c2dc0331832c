// SPDX-License-Identifier: Apache-2.0
#pragma once
// Replay of a recorded session: a video file (anything OpenCV's video I/O reads) or a folder
// of images (PNG, JPEG, BMP, PPM, TIFF; taken in name order), at the mode's rate, optionally
// looping. Frames keep their recorded size; the camera worker checks it against the
// calibration.
#include <chrono>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "vision/CameraSource.hpp"

namespace wb::plugins {

class FileSource : public vision::CameraSource {
 public:
  explicit FileSource(vision::SourceSpec spec);
  std::string describe() const override;
  bool open(std::string& error) override;
  bool grab(cv::Mat& bgr, std::string& error) override;
  void close() override;
  /// The image files of a folder in name order (what a replay of it shows).
  static std::vector<std::string> imagesIn(const std::string& dir);

 private:
  bool next(cv::Mat& bgr, std::string& error);

  vision::SourceSpec spec_;
  std::vector<std::string> images_;
  std::size_t index_ = 0;
  cv::VideoCapture video_;
  bool isVideo_ = false;
  std::chrono::steady_clock::time_point next_{};
};

}  // namespace wb::plugins
