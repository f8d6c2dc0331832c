// SPDX-License-Identifier: Apache-2.0
#include "RedrawThrottle.hpp"

#include <QEvent>
#include <QWidget>

namespace wb::widgets {

RedrawThrottle::RedrawThrottle(QWidget* owner, std::function<void()> redraw, int intervalMs)
    : QObject(owner), owner_(owner), redraw_(std::move(redraw)) {
  timer_.setSingleShot(true);
  timer_.setInterval(intervalMs);
  connect(&timer_, &QTimer::timeout, this, [this] {
    if (pending_ && owner_->isVisible()) flush();
  });
  owner_->installEventFilter(this);
}

void RedrawThrottle::request() {
  pending_ = true;
  if (owner_->isVisible() && !timer_.isActive()) timer_.start();
}

void RedrawThrottle::flush() {
  if (!pending_) return;
  pending_ = false;
  redraw_();
}

bool RedrawThrottle::eventFilter(QObject* watched, QEvent* event) {
  if (watched == owner_ && event->type() == QEvent::Show && pending_) timer_.start(0);
  return QObject::eventFilter(watched, event);
}

}  // namespace wb::widgets
