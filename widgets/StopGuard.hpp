// SPDX-License-Identifier: Apache-2.0
#pragma once
// The E-STOP that nothing in the GUI can block. One object per application, an event filter
// on QApplication, so it sees every event before any widget does:
// - Esc anywhere (a text field, an open menu or combo popup, a modal or file dialog, a
//   message box) requests a stop; the key still does what it does there (closes the dialog).
// - A press inside a registered E-STOP button's screen area requests a stop even when another
//   widget has grabbed the mouse (an open popup, a drag).
// - A modal window blocks every other window's mouse input, so while one is shown, each
//   registered E-STOP gets a twin: a small window owned by the modal one (hence not blocked),
//   on top, at the same place on screen. Removed with the modal window.
#include <QObject>
#include <QPointer>
#include <QString>
#include <QVector>

class QPushButton;
class QWidget;

namespace wb::widgets {

class StopGuard : public QObject {
  Q_OBJECT
 public:
  explicit StopGuard(QObject* parent = nullptr);
  ~StopGuard() override;
  /// An E-STOP button (or tool button) whose screen area always stops.
  void addStopButton(QWidget* button);
  /// The twins shown over the modal window `modal` (empty when none).
  QVector<QPushButton*> twinsOver(const QWidget* modal) const;

 signals:
  /// `how`: "Esc", "E-STOP", "E-STOP (over a dialog)".
  void stopRequested(const QString& how);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void addTwins(QWidget* modal);
  bool insideAStopButton(const QPoint& global, const QObject* receiver) const;

  QVector<QPointer<QWidget>> buttons_;
  struct Twin {
    QPointer<QWidget> modal;
    QPointer<QPushButton> button;
  };
  QVector<Twin> twins_;
};

}  // namespace wb::widgets
