// SPDX-License-Identifier: Apache-2.0
#include "FileSource.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

namespace wb::plugins {

namespace fs = std::filesystem;

FileSource::FileSource(vision::SourceSpec spec) : spec_(std::move(spec)) {}

std::string FileSource::describe() const {
  return "file " + spec_.location + (isVideo_ ? "" : " (" + std::to_string(images_.size()) + " images)") + " @" +
         std::to_string(static_cast<int>(spec_.mode.fps)) + " fps" + (spec_.loop ? ", looping" : "");
}

std::vector<std::string> FileSource::imagesIn(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".ppm" || ext == ".pgm" || ext == ".tif" ||
        ext == ".tiff")
      out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool FileSource::open(std::string& error) {
  close();
  const std::string& p = spec_.location;
  std::error_code ec;
  if (p.empty() || !fs::exists(p, ec)) {
    error = "file camera: '" + p + "' does not exist";
    return false;
  }
  if (!(spec_.mode.fps > 0)) {
    error = "file camera: the replay rate must be > 0 fps";
    return false;
  }
  if (fs::is_directory(p, ec)) {
    images_ = imagesIn(p);
    if (images_.empty()) {
      error = "file camera: the folder '" + p + "' holds no images (png, jpg, bmp, ppm, pgm, tif)";
      return false;
    }
    isVideo_ = false;
  } else if (!cv::imread(p, cv::IMREAD_UNCHANGED).empty()) {
    images_ = {p};  // one still image: replayed as a constant scene
    isVideo_ = false;
  } else {
    if (!video_.open(p) || !video_.isOpened()) {
      error = "file camera: '" + p + "' is neither an image folder, an image nor a video OpenCV can read";
      return false;
    }
    isVideo_ = true;
  }
  index_ = 0;
  next_ = std::chrono::steady_clock::now();
  return true;
}

void FileSource::close() {
  if (video_.isOpened()) video_.release();
  images_.clear();
}

bool FileSource::next(cv::Mat& bgr, std::string& error) {
  cv::Mat img;
  if (isVideo_) {
    if (!video_.read(img) || img.empty()) {
      if (!spec_.loop) {
        error = "file camera: end of " + spec_.location;
        return false;
      }
      video_.set(cv::CAP_PROP_POS_FRAMES, 0);
      if (!video_.read(img) || img.empty()) {
        error = "file camera: " + spec_.location + " cannot be rewound";
        return false;
      }
    }
  } else {
    if (index_ >= images_.size()) {
      if (!spec_.loop) {
        error = "file camera: end of the " + std::to_string(images_.size()) + " images in " + spec_.location;
        return false;
      }
      index_ = 0;
    }
    const std::string& f = images_[index_++];
    img = cv::imread(f, cv::IMREAD_COLOR);
    if (img.empty()) {
      error = "file camera: cannot read the image " + f;
      return false;
    }
  }
  if (img.channels() == 1) cv::cvtColor(img, bgr, cv::COLOR_GRAY2BGR);
  else bgr = img;
  return true;
}

bool FileSource::grab(cv::Mat& bgr, std::string& error) {
  if (!isVideo_ && images_.empty()) {
    error = "file camera: not open";
    return false;
  }
  next_ += std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1.0 / spec_.mode.fps));
  const auto now = std::chrono::steady_clock::now();
  if (next_ > now) std::this_thread::sleep_until(next_);
  else next_ = now;
  return next(bgr, error);
}

}  // namespace wb::plugins
