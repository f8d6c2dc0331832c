// SPDX-License-Identifier: Apache-2.0
#include "record/SampleDrain.hpp"
#include "util/ProcessStats.hpp"

#include <chrono>

namespace wb::record {

namespace {
std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

SampleDrain::SampleDrain(concurrency::SpscRing<engine::CycleSample>& source, concurrency::SpscRing<engine::CycleSample>* forward,
                         Observer observer)
    : source_(source), forward_(forward), observer_(std::move(observer)) {}

void SampleDrain::start() {
  if (thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread([this] {
    util::nameThisThread("wb-drain");
    while (!stop_.load()) {
      drainOnce();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
}

void SampleDrain::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  drainOnce();
  stopRecording("the run ended");
}

void SampleDrain::drainOnce() {
  std::lock_guard<std::mutex> lock(mutex_);
  engine::CycleSample s;
  while (source_.tryPop(s)) {
    if (recorder_.isOpen()) recorder_.write(s);
    if (observer_) observer_(s);
    if (forward_ && !forward_->tryPush(s)) ++forwardDropped_;
  }
  const std::int64_t now = nowNs();
  if (now - lastFlushNs_ >= 50000000) {  // twice per 100 ms: at most ~100 ms are ever unwritten
    recorder_.flush();
    lastFlushNs_ = now;
  }
}

bool SampleDrain::startRecording(const std::string& path, const RunInfo& info, std::string& error) {
  std::lock_guard<std::mutex> lock(mutex_);
  return recorder_.open(path, info, error);
}

void SampleDrain::stopRecording(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  recorder_.close(reason);
}

bool SampleDrain::recording() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return recorder_.isOpen();
}

}  // namespace wb::record
