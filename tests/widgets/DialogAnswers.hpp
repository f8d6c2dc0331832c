// SPDX-License-Identifier: Apache-2.0
#pragma once
// Answering the window's message boxes from a test: the answer is posted before the call that
// opens the box (exec() blocks), and it waits for the box to be up, 10 s at most.
#include <QAbstractButton>
#include <QApplication>
#include <QMessageBox>
#include <QTimer>

// Press `button` on the next message box; its text goes to `text` (which must outlive it).
inline void answerNextQuestion(QMessageBox::StandardButton button, QString* text = nullptr, int tries = 100) {
  QTimer::singleShot(100, [=] {
    for (QWidget* w : QApplication::topLevelWidgets())
      if (auto* box = qobject_cast<QMessageBox*>(w); box && box->isVisible()) {
        if (text) *text = box->text();
        box->button(button)->click();
        return;
      }
    if (tries > 0) answerNextQuestion(button, text, tries - 1);  // not up yet
  });
}

// Click the button labelled `label` (a custom one, such as Restore or Discard) on the next box.
inline void clickWhenUp(const QString& label, int tries = 100) {
  QTimer::singleShot(100, [label, tries] {
    for (QWidget* top : QApplication::topLevelWidgets())
      if (auto* box = qobject_cast<QMessageBox*>(top); box && box->isVisible())
        for (QAbstractButton* b : box->buttons())
          if (b->text() == label) {
            b->click();
            return;  // the click ends the dialog: the lists walked here are stale
          }
    if (tries > 0) clickWhenUp(label, tries - 1);  // not up yet
  });
}
