// SPDX-License-Identifier: Apache-2.0
#pragma once
// Redraws of a panel fed at the engine's sample rate, at most every `intervalMs` and only
// while the panel is shown: a hidden dock (another tab in front, closed) costs nothing until
// it is shown again. Every repaint of a window that holds the 3D view is composed through
// OpenGL, so fewer repaints are the cheapest frames.
#include <QObject>
#include <QTimer>
#include <functional>

class QWidget;

namespace wb::widgets {

class RedrawThrottle : public QObject {
  Q_OBJECT
 public:
  RedrawThrottle(QWidget* owner, std::function<void()> redraw, int intervalMs = 100);
  /// New data: redraw within the interval (or when the owner is next shown).
  void request();
  /// Redraw now if a request is pending (before reading what is drawn).
  void flush();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  QWidget* owner_;
  std::function<void()> redraw_;
  QTimer timer_;
  bool pending_ = false;
};

}  // namespace wb::widgets
