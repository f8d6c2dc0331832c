// SPDX-License-Identifier: Apache-2.0
#include "vision/CameraWorker.hpp"
#include "util/ProcessStats.hpp"

#include <chrono>
#include <cmath>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace wb::vision {

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); }
}  // namespace

bool scaleCamera(const Camera& c, int width, int height, Camera& out) {
  if (width <= 0 || height <= 0 || std::abs(static_cast<double>(width) * c.height - static_cast<double>(height) * c.width) > 0.5)
    return false;
  out = c;
  const double s = static_cast<double>(width) / c.width;
  out.K.row(0) *= s;
  out.K.row(1) *= s;
  out.K(2, 2) = 1;
  out.width = width;
  out.height = height;
  return true;
}

CameraWorker::CameraWorker(std::unique_ptr<CameraSource> source, Camera camera, const model::RobotModel& robot,
                           std::shared_ptr<const SharedScene> scene, PipelineOptions pipeline)
    : source_(std::move(source)), configured_(camera), camera_(std::move(camera)), scene_(std::move(scene)), silhouette_(robot),
      pipeline_(std::move(pipeline)) {}

CameraWorker::~CameraWorker() { stop(); }

bool CameraWorker::start(std::string& error) {
  stop();
  if (!source_->open(error)) {
    std::lock_guard<std::mutex> l(statsMutex_);
    stats_.error = error;
    return false;
  }
  stop_ = false;
  running_ = true;
  {
    std::lock_guard<std::mutex> l(statsMutex_);
    stats_ = {};
    stats_.running = true;
  }
  wantBackground_ = true;
  thread_ = std::thread([this] {
    util::nameThisThread("wb-camera");
    run();
  });
  return true;
}

void CameraWorker::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  source_->close();
  running_ = false;
  std::lock_guard<std::mutex> l(statsMutex_);
  stats_.running = false;
}

CameraStats CameraWorker::stats() const {
  std::lock_guard<std::mutex> l(statsMutex_);
  CameraStats s = stats_;
  s.dropped = fusionBox_.dropped();
  return s;
}

bool CameraWorker::prepare(const cv::Mat& bgr, std::string& error) {
  if (bgr.cols == camera_.width && bgr.rows == camera_.height) return true;
  Camera scaled;
  if (!scaleCamera(camera_, bgr.cols, bgr.rows, scaled)) {
    error = "camera " + camera_.name + ": a " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
            " frame does not match its calibration's " + std::to_string(camera_.width) + "x" + std::to_string(camera_.height) +
            " (another aspect ratio)";
    return false;
  }
  camera_ = scaled;  // a binned mode of the calibrated sensor
  wantBackground_ = true;
  return true;
}

void CameraWorker::run() {
  std::uint64_t seq = 0;
  auto windowStart = Clock::now();
  std::uint64_t windowFrames = 0;
  const auto fast = cv::FastFeatureDetector::create(20);
  cv::Mat bgr;
  while (!stop_) {
    std::string error;
    if (!source_->grab(bgr, error)) {
      std::lock_guard<std::mutex> l(statsMutex_);
      stats_.error = error;
      stats_.running = false;
      break;
    }
    const auto t0 = Clock::now();
    if (bgr.empty() || bgr.type() != CV_8UC3 || !prepare(bgr, error)) {
      std::lock_guard<std::mutex> l(statsMutex_);
      stats_.error = error.empty() ? "camera " + camera_.name + ": the source gave an empty or non-BGR frame" : error;
      continue;
    }
    const Eigen::VectorXd q = scene_ ? scene_->pose() : Eigen::VectorXd();
    if (q.size() > 0) silhouette_.setPose(q);
    CameraResult r;
    r.armMask = silhouette_.armMask(camera_);
    if (wantBackground_.exchange(false)) {
      cv::Mat empty;
      if (!source_->background(empty) || empty.size() != bgr.size()) empty = bgr;
      pipeline_.setBackground(empty, r.armMask);
      const SceneOptions o;  // the cell's table
      pipeline_.setWorkspace(workspaceRegion(camera_, o.tableCentre, o.tableHalfX, o.tableHalfY, 0.5));
    }
    r.camera = camera_;
    r.frame.image = bgr.clone();
    r.frame.seq = ++seq;
    r.frame.stamp = seconds(t0);
    r.blobs = pipeline_.process(r.frame.image, r.armMask);
    r.times = pipeline_.times();
    r.change = pipeline_.changeMask().clone();
    if (wantEdges_) r.edges = ScenePipeline::scharrEdges(r.frame.image);
    if (wantCorners_) {
      cv::Mat grey;
      cv::cvtColor(r.frame.image, grey, cv::COLOR_BGR2GRAY);
      std::vector<cv::KeyPoint> kp;
      fast->detect(grey, kp);
      for (const auto& k : kp) r.corners.push_back(k.pt);
    }
    r.processSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
    const double processMs = r.processSeconds * 1e3;
    viewBox_.publish(r);
    fusionBox_.publish(std::move(r));
    ++windowFrames;
    const double window = std::chrono::duration<double>(Clock::now() - windowStart).count();
    std::lock_guard<std::mutex> l(statsMutex_);
    ++stats_.frames;
    stats_.processMs = processMs;
    stats_.error.clear();
    if (window >= 0.5) {
      stats_.fps = static_cast<double>(windowFrames) / window;
      windowFrames = 0;
      windowStart = Clock::now();
    }
  }
  running_ = false;
}

}  // namespace wb::vision
