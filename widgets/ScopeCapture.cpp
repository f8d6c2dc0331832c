// SPDX-License-Identifier: Apache-2.0
#include "ScopeCapture.hpp"

#include <algorithm>

namespace wb::widgets {

void ScopeCapture::setSettings(const ScopeSettings& s) {
  s_ = s;
  s_.window = std::max(0.01, s_.window);
  s_.preTrigger = std::clamp(s_.preTrigger, 0.0, 1.0);
  s_.triggerSlot = std::clamp(s_.triggerSlot, 0, link::kMonitorSlots - 1);
  s_.triggerAxis = std::clamp(s_.triggerAxis, 0, 7);
  pending_ = false;
  stopped_ = false;
}

void ScopeCapture::clear() {
  history_.clear();
  frame_.clear();
  pending_ = stopped_ = frameTriggered_ = rollDirty_ = false;
  triggers_ = 0;
  ++serial_;
}

double ScopeCapture::channel(const ScopePoint& p) const {
  return p.v[static_cast<std::size_t>(s_.triggerSlot)][static_cast<std::size_t>(s_.triggerAxis)];
}

void ScopeCapture::add(double t, const link::MonitorValues& m) {
  ScopePoint p;
  p.t = t;
  for (std::size_t k = 0; k < m.size(); ++k) {
    p.v[k] = m[k].v;
    types_[k] = m[k].type;
  }
  if (!history_.empty() && t <= history_.back().t) history_.clear();  // a new run restarts time
  const bool havePrev = !history_.empty();
  const double prev = havePrev ? channel(history_.back()) : 0;
  const double prevT = havePrev ? history_.back().t : t;
  history_.push_back(p);
  // Keep what a triggered frame can need: a window before the newest point and a bit more.
  const double keep = 2.0 * s_.window;
  while (history_.size() > 2 && history_.front().t < t - keep) history_.pop_front();

  if (s_.mode == ScopeMode::Roll) {
    if (!frozen_) rollDirty_ = true, frameTriggered_ = false, ++serial_;
    return;
  }
  if (stopped_) return;
  // Armed from the first point on: a trigger that comes early has a shorter pre-trigger part.
  if (!pending_ && havePrev) {
    const double now = channel(p);
    const bool crossed = s_.edge == ScopeEdge::Rising ? (prev < s_.level && now >= s_.level)
                                                      : (prev > s_.level && now <= s_.level);
    if (crossed) {
      // The crossing time, interpolated between the two cycles.
      const double f = now != prev ? (s_.level - prev) / (now - prev) : 1.0;
      pendingAt_ = prevT + f * (t - prevT);
      pending_ = true;
      ++triggers_;
    }
  }
  if (pending_ && t >= pendingAt_ + (1 - s_.preTrigger) * s_.window) completeTrigger();
  if (s_.mode == ScopeMode::Auto && !pending_ && !frozen_ && t - lastTriggerOrFrame_ > s_.window) {
    rollDirty_ = true;
    frameTriggered_ = false;
    ++serial_;
  }
}

const std::vector<ScopePoint>& ScopeCapture::frame() const {
  if (rollDirty_) rollFrame();
  return frame_;
}

void ScopeCapture::rollFrame() const {
  rollDirty_ = false;
  frame_.clear();
  if (history_.empty()) return;
  const double t1 = history_.back().t, t0 = t1 - s_.window;
  for (const auto& p : history_)
    if (p.t >= t0) frame_.push_back(p);
}

void ScopeCapture::completeTrigger() {
  pending_ = false;
  lastTriggerOrFrame_ = history_.back().t;
  if (frozen_) return;
  const double t0 = pendingAt_ - s_.preTrigger * s_.window, t1 = pendingAt_ + (1 - s_.preTrigger) * s_.window;
  frame_.clear();
  for (const auto& p : history_)
    if (p.t >= t0 && p.t <= t1) {
      frame_.push_back(p);
      frame_.back().t -= pendingAt_;
    }
  frameTriggered_ = true;
  rollDirty_ = false;
  frameTrigger_ = pendingAt_;
  ++serial_;
  if (s_.mode == ScopeMode::Single) stopped_ = true;
}

}  // namespace wb::widgets
