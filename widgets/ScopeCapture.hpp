// SPDX-License-Identifier: Apache-2.0
#pragma once
// The servo monitor's acquisition, as an oscilloscope does it: the monitor slots of each
// engine cycle go into a history; the display frame is either the last `window` seconds
// (roll) or a window around a trigger (a channel crossing a level on a chosen edge, with a
// pre-trigger share). Auto falls back to rolling when no trigger comes within a window;
// single stops after one capture. Plain C++ so the panel's logic is testable on its own.
#include <array>
#include <cstdint>
#include <deque>
#include <vector>

#include "link/Monitor.hpp"

namespace wb::widgets {

struct ScopePoint {
  double t = 0;  ///< s (engine time)
  std::array<std::array<double, 8>, link::kMonitorSlots> v{};
};

enum class ScopeMode : std::uint8_t { Roll, Auto, Normal, Single };
enum class ScopeEdge : std::uint8_t { Rising, Falling };

struct ScopeSettings {
  double window = 2.0;  ///< s shown
  ScopeMode mode = ScopeMode::Roll;
  int triggerSlot = 0, triggerAxis = 0;
  double level = 0;  ///< in the slot's unit
  ScopeEdge edge = ScopeEdge::Rising;
  double preTrigger = 0.25;  ///< share of the window before the trigger
};

class ScopeCapture {
 public:
  void setSettings(const ScopeSettings& s);
  const ScopeSettings& settings() const { return s_; }
  /// Start over (history, trigger state); single mode arms again.
  void clear();
  void add(double t, const link::MonitorValues& m);
  /// Frozen: the frame stops changing (acquisition goes on in the background).
  void setFrozen(bool f) { frozen_ = f; }
  bool frozen() const { return frozen_; }

  /// The frame to draw: times relative to the trigger (triggered) or absolute (rolling).
  const std::vector<ScopePoint>& frame() const;
  bool frameTriggered() const { return frameTriggered_; }
  double frameTriggerTime() const { return frameTrigger_; }
  /// Bumped whenever frame() changed.
  std::uint64_t frameSerial() const { return serial_; }
  /// Single mode has captured and stopped; clear() re-arms.
  bool stopped() const { return stopped_; }
  std::uint64_t triggers() const { return triggers_; }
  /// Slot types of the newest point (what the controller reported).
  const link::MonitorTypes& types() const { return types_; }
  std::size_t historySize() const { return history_.size(); }

 private:
  void rollFrame() const;
  void completeTrigger();
  double channel(const ScopePoint& p) const;

  ScopeSettings s_;
  std::deque<ScopePoint> history_;
  mutable std::vector<ScopePoint> frame_;
  mutable bool rollDirty_ = false;  // rolling: the frame is cut from the history when asked for
  link::MonitorTypes types_{};
  bool frozen_ = false, stopped_ = false, frameTriggered_ = false;
  bool pending_ = false;  // a trigger seen, waiting for its post-trigger part
  double pendingAt_ = 0, frameTrigger_ = 0;
  double lastTriggerOrFrame_ = 0;  // auto mode: when the last triggered frame came
  std::uint64_t serial_ = 0, triggers_ = 0;
};

}  // namespace wb::widgets
