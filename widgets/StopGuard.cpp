// SPDX-License-Identifier: Apache-2.0
#include "StopGuard.hpp"

#include <QApplication>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPushButton>
#include <QTimer>
#include <QWidget>

namespace wb::widgets {

StopGuard::StopGuard(QObject* parent) : QObject(parent) { qApp->installEventFilter(this); }

StopGuard::~StopGuard() {
  if (qApp) qApp->removeEventFilter(this);
  for (auto& t : twins_) delete t.button.data();
}

void StopGuard::addStopButton(QWidget* button) {
  if (button) buttons_.push_back(button);
}

QVector<QPushButton*> StopGuard::twinsOver(const QWidget* modal) const {
  QVector<QPushButton*> out;
  for (const auto& t : twins_)
    if (t.modal == modal && t.button) out.push_back(t.button);
  return out;
}

bool StopGuard::insideAStopButton(const QPoint& global, const QObject* receiver) const {
  for (const auto& b : buttons_) {
    if (!b || !b->isVisible()) continue;
    if (receiver == b || (receiver->isWidgetType() && b->isAncestorOf(static_cast<const QWidget*>(receiver))))
      continue;  // the button's own click stops by itself
    if (QRect(b->mapToGlobal(QPoint(0, 0)), b->size()).contains(global)) return true;
  }
  return false;
}

void StopGuard::addTwins(QWidget* modal) {
  for (const auto& t : twins_)
    if (t.modal == modal) return;
  for (const auto& b : buttons_) {
    if (!b || !b->isVisible() || b->window() == modal) continue;
    // Owned by the modal window: Qt does not block a window's own children.
    auto* twin = new QPushButton(tr("E-STOP"), modal);
    twin->setWindowFlags(Qt::Tool | Qt::FramelessWindowHint | Qt::WindowStaysOnTopHint | Qt::WindowDoesNotAcceptFocus);
    twin->setAttribute(Qt::WA_ShowWithoutActivating);
    twin->setFocusPolicy(Qt::NoFocus);
    twin->setObjectName(QStringLiteral("estopTwin"));
    twin->setToolTip(tr("Stop commanding motion now (Esc); works while this dialog is open"));
    twin->setStyleSheet(
        QStringLiteral("QPushButton { background: #c62828; color: white; font-weight: bold; border: 2px solid #7f0000; }"));
    twin->setGeometry(QRect(b->mapToGlobal(QPoint(0, 0)), b->size().expandedTo(QSize(80, 28))));
    connect(twin, &QPushButton::clicked, this, [this] { emit stopRequested(QStringLiteral("E-STOP (over a dialog)")); });
    twin->show();
    // The modal window maps after its Show event: raise the twin once it is on screen.
    QTimer::singleShot(0, twin, [twin] { twin->raise(); });
    twins_.push_back({modal, twin});
  }
}

bool StopGuard::eventFilter(QObject* watched, QEvent* event) {
  switch (event->type()) {
    case QEvent::ShortcutOverride:
    case QEvent::KeyPress: {
      const auto* k = static_cast<QKeyEvent*>(event);
      if (k->key() == Qt::Key_Escape && !k->isAutoRepeat()) emit stopRequested(QStringLiteral("Esc"));
      break;
    }
    case QEvent::MouseButtonPress:
    case QEvent::MouseButtonDblClick: {
      const auto* m = static_cast<QMouseEvent*>(event);
      if (insideAStopButton(m->globalPos(), watched)) emit stopRequested(QStringLiteral("E-STOP"));
      break;
    }
    case QEvent::Show:
      if (watched->isWidgetType()) {
        auto* w = static_cast<QWidget*>(watched);
        if (w->isWindow() && w->isModal()) addTwins(w);
      }
      break;
    case QEvent::Hide:
      if (watched->isWidgetType() && static_cast<QWidget*>(watched)->isWindow()) {
        QVector<QPushButton*> gone;
        for (int i = twins_.size() - 1; i >= 0; --i) {
          if (twins_[i].modal && twins_[i].modal != watched && twins_[i].button) continue;
          gone.push_back(twins_[i].button);
          twins_.removeAt(i);
        }
        for (auto* b : gone) delete b;  // after the list is settled: deleting sends events too
      }
      break;
    default: break;
  }
  return false;
}

}  // namespace wb::widgets
