// SPDX-License-Identifier: Apache-2.0
#pragma once
// The single consumer of the engine's sample ring, on its own thread: every few
// milliseconds it takes all samples, writes them to the recording (when one is open,
// flushed at least every 100 ms), hands them to an optional observer and forwards them to
// an optional second ring for the GUI (which may drop when the GUI is slow; the engine's
// ring never does).
#include <atomic>
#include <functional>
#include <mutex>
#include <thread>

#include "engine/Sample.hpp"
#include "concurrency/SpscRing.hpp"
#include "record/CsvRecorder.hpp"

namespace wb::record {

class SampleDrain {
 public:
  using Observer = std::function<void(const engine::CycleSample&)>;
  /// `source` is the engine's ring; `forward` (may be null) receives a copy of every sample.
  SampleDrain(concurrency::SpscRing<engine::CycleSample>& source, concurrency::SpscRing<engine::CycleSample>* forward = nullptr,
              Observer observer = {});
  ~SampleDrain() { stop(); }

  void start();
  /// Drain what is left, close the recording, join.
  void stop();
  /// Take everything available now (the drain thread does this on its own).
  void drainOnce();

  /// Start (or switch) recording to `path`; thread-safe. False with `error`.
  [[nodiscard]] bool startRecording(const std::string& path, const RunInfo& info, std::string& error);
  /// Close the recording; `reason` goes into its sidecar.
  void stopRecording(const std::string& reason = "stopped by the user");
  bool recording() const;
  std::uint64_t forwardDropped() const { return forwardDropped_.load(); }

 private:
  concurrency::SpscRing<engine::CycleSample>& source_;
  concurrency::SpscRing<engine::CycleSample>* forward_;
  Observer observer_;
  mutable std::mutex mutex_;  // guards the recorder (drain thread vs the caller of start/stopRecording)
  CsvRecorder recorder_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> forwardDropped_{0};
  std::int64_t lastFlushNs_ = 0;
};

}  // namespace wb::record
