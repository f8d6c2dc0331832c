// SPDX-License-Identifier: Apache-2.0
#include "vision/VisionRig.hpp"
#include "util/ProcessStats.hpp"

#include <chrono>
#include <cmath>

namespace wb::vision {

namespace {
using Clock = std::chrono::steady_clock;
}

VisionRig::VisionRig(const model::RobotModel& robot, RigOptions opt) : robot_(robot), opt_(opt) {}

VisionRig::~VisionRig() { stop(); }

void VisionRig::addCamera(std::unique_ptr<CameraSource> source, Camera camera, PipelineOptions pipeline) {
  stop();
  workers_.push_back(std::make_unique<CameraWorker>(std::move(source), std::move(camera), robot_, scene_, std::move(pipeline)));
}

bool VisionRig::start(std::string& error) {
  stop();
  error.clear();
  int started = 0;
  for (auto& w : workers_) {
    std::string e;
    if (w->start(e)) ++started;
    else error += (error.empty() ? "" : "\n") + e;
  }
  if (started < 2) {
    error += std::string(error.empty() ? "" : "\n") + "vision: fusion needs two running cameras, " + std::to_string(started) +
             " started";
    for (auto& w : workers_) w->stop();
    return false;
  }
  {
    std::lock_guard<std::mutex> l(snapMutex_);
    snap_ = {};
  }
  stop_ = false;
  running_ = true;
  thread_ = std::thread([this] {
    util::nameThisThread("wb-fusion");
    fuseLoop();
  });
  return true;
}

void VisionRig::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  for (auto& w : workers_) w->stop();
  running_ = false;
}

RigSnapshot VisionRig::snapshot() const {
  std::lock_guard<std::mutex> l(snapMutex_);
  return snap_;
}

void VisionRig::fuseLoop() {
  Fusion fusion(opt_.fusion);
  const auto t0 = Clock::now();
  std::vector<CameraResult> results(workers_.size());
  std::vector<bool> fresh(workers_.size());
  Clock::time_point last{};
  double meanPeriod = 0, varPeriod = 0;  // exponentially weighted, ~the last 50 rounds
  std::uint64_t rounds = 0, timeouts = 0;
  while (!stop_) {
    // Wait for every running camera to refresh, at most `timeout`.
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opt_.timeout));
    std::size_t got = 0, live = 0;
    for (std::size_t i = 0; i < workers_.size(); ++i) {
      fresh[i] = false;
      if (!workers_[i]->running()) continue;
      ++live;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (workers_[i]->forFusion().waitTake(results[i], std::max(left, std::chrono::milliseconds(0)))) {
        fresh[i] = true;
        ++got;
      }
      if (stop_) return;
    }
    if (live == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      continue;
    }
    if (got == 0) continue;  // nothing new: nothing to fuse
    if (got < live) ++timeouts;
    const auto f0 = Clock::now();
    std::vector<CameraBlobs> views;
    for (std::size_t i = 0; i < workers_.size(); ++i)
      if (fresh[i]) views.push_back({&results[i].camera, results[i].blobs, static_cast<int>(i)});
    const double now = std::chrono::duration<double>(f0 - t0).count();
    const auto& objects = fusion.update(views, now);
    feed_->publish(toObstacleSet(objects, now, opt_.margin));
    const auto f1 = Clock::now();
    ++rounds;
    double period = 0;
    if (last != Clock::time_point{}) {
      period = std::chrono::duration<double>(f0 - last).count() * 1e3;
      const double a = rounds < 3 ? 1.0 : 0.02;
      const double d = period - meanPeriod;
      meanPeriod += a * d;
      varPeriod = (1 - a) * (varPeriod + a * d * d);
    }
    last = f0;
    std::lock_guard<std::mutex> l(snapMutex_);
    snap_.objects = objects;
    snap_.rounds = rounds;
    snap_.timeouts = timeouts;
    snap_.fusionMs = std::chrono::duration<double>(f1 - f0).count() * 1e3;
    snap_.periodMs = period;
    snap_.jitterMs = std::sqrt(std::max(varPeriod, 0.0));
  }
}

}  // namespace wb::vision
