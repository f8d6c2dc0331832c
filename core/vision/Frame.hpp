// SPDX-License-Identifier: Apache-2.0
#pragma once
// A camera frame and the one-slot mailbox a camera thread publishes into: the reader always
// takes the freshest item; an item not taken before the next arrives is dropped (counted).
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>

namespace wb::vision {

struct Frame {
  cv::Mat image;          ///< BGR, 8 bit
  std::uint64_t seq = 0;  ///< per camera, from 1
  double stamp = 0;       ///< s, the source's clock at capture
};

template <class T>
class Mailbox {
 public:
  /// Writer: replace the slot's item (the previous one, if unread, is dropped).
  void publish(T f) {
    {
      std::lock_guard<std::mutex> lock(m_);
      if (fresh_) ++dropped_;
      slot_ = std::move(f);
      fresh_ = true;
      ++published_;
    }
    cv_.notify_all();
  }
  /// Reader: the freshest item if one arrived since the last take.
  bool take(T& out) {
    std::lock_guard<std::mutex> lock(m_);
    if (!fresh_) return false;
    out = slot_;  // cv::Mat shares the pixels; the writer's next frame is a new buffer
    fresh_ = false;
    return true;
  }
  /// Reader: wait up to `timeout` for a fresh item.
  bool waitTake(T& out, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(m_);
    if (!cv_.wait_for(lock, timeout, [this] { return fresh_; })) return false;
    out = slot_;
    fresh_ = false;
    return true;
  }
  /// Reader: the last item published, fresh or not (a viewer's copy; does not take it).
  bool peek(T& out) const {
    std::lock_guard<std::mutex> lock(m_);
    if (published_ == 0) return false;
    out = slot_;
    return true;
  }
  bool hasFresh() const {
    std::lock_guard<std::mutex> lock(m_);
    return fresh_;
  }
  std::uint64_t dropped() const {
    std::lock_guard<std::mutex> lock(m_);
    return dropped_;
  }
  std::uint64_t published() const {
    std::lock_guard<std::mutex> lock(m_);
    return published_;
  }

 private:
  mutable std::mutex m_;
  std::condition_variable cv_;
  T slot_{};
  bool fresh_ = false;
  std::uint64_t dropped_ = 0, published_ = 0;
};

using FrameMailbox = Mailbox<Frame>;

}  // namespace wb::vision
