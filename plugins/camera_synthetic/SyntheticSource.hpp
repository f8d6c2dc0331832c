// SPDX-License-Identifier: Apache-2.0
#pragma once
// The synthetic camera: renders the cell (table, the arm at the shared pose, the shared
// obstacles) through a calibrated camera at the mode's size and rate. The default source
// when no camera is attached, so the whole obstacle loop runs anywhere.
#include <chrono>
#include <optional>

#include "vision/CameraSource.hpp"

namespace wb::plugins {

class SyntheticSource : public vision::CameraSource {
 public:
  explicit SyntheticSource(vision::SourceSpec spec);
  std::string describe() const override;
  bool open(std::string& error) override;
  bool grab(cv::Mat& bgr, std::string& error) override;
  bool background(cv::Mat& bgr) override;

 private:
  void sync();

  vision::SourceSpec spec_;
  vision::Camera camera_;  // at the mode's size
  std::optional<vision::SyntheticScene> scene_;
  std::chrono::steady_clock::time_point next_{};
};

}  // namespace wb::plugins
