// SPDX-License-Identifier: Apache-2.0
#include "ArmStateSource.hpp"

#include <algorithm>
#include <cmath>

namespace wb::coreqt {

ArmStateSource::ArmStateSource(concurrency::LatestValue<engine::ArmState>& buffer, double hz, QObject* parent)
    : QObject(parent), buffer_(buffer) {
  setRate(hz);
  connect(&timer_, &QTimer::timeout, this, &ArmStateSource::poll);
  timer_.start();
}

void ArmStateSource::poll() {
  if (!buffer_.read(last_)) return;
  bool changed = force_ || emitted_.size() != last_.dof;
  for (int i = 0; i < last_.dof && !changed; ++i) changed = std::abs(last_.q[i] - emitted_[i]) > kUnchanged;
  if (!changed) return;
  force_ = false;
  emitted_.resize(last_.dof);
  for (int i = 0; i < last_.dof; ++i) emitted_[i] = last_.q[i];
  emit armStateChanged(emitted_);
}

void ArmStateSource::setRate(double hz) {
  timer_.setInterval(static_cast<int>(std::lround(1000.0 / std::clamp(hz, 1.0, 1000.0))));
}

void ArmStateSource::refresh() {
  force_ = true;
  poll();
}

}  // namespace wb::coreqt
