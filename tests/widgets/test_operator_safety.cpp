// SPDX-License-Identifier: Apache-2.0
// The operator's safety in the real window on the simulated RV-2F: the E-STOP and Esc stop a
// move whatever is open (every dialog the window has, menus, combo popups, text fields, a
// drag), the GUI-liveness stop, the stopped state shown everywhere with motion controls
// refused, no motion from groove clicks, arrow keys or the wheel, Run refused on a bad path,
// the preview ghost, and the questions before switching robots.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDialog>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMessageBox>
#include <QPushButton>
#include <QSlider>
#include <QTest>
#include <QTimer>
#include <QToolButton>
#include <QWheelEvent>
#include <chrono>
#include <functional>
#include <thread>

#include "ArmView.hpp"
#include "ControllerExplorerPanel.hpp"
#include "SplineErrorPanel.hpp"
#include "IoPanel.hpp"
#include "JogPanel.hpp"
#include "JointPanel.hpp"
#include "MainWindow.hpp"
#include "StopGuard.hpp"
#include "TrajectoryPanel.hpp"
#include "WidgetTestMain.hpp"
#include "qt/EngineController.hpp"

using wb::app::MainWindow;
using wb::engine::EngineCommand;
using wb::engine::StopReason;

namespace {

bool waitFor(const std::function<bool()>& done, int ms) {
  QElapsedTimer t;
  t.start();
  while (!done()) {
    if (t.elapsed() > ms) return false;
    QTest::qWait(10);
  }
  return true;
}

StopReason stopOf(MainWindow& w) { return w.engine()->lastStatus().stop; }

/// Reset any stop, then a slow J1 move towards its farther limit: many seconds of motion.
bool startLongMove(MainWindow& w) {
  w.engine()->post(EngineCommand::simple(EngineCommand::Type::ResetStop));
  if (!waitFor([&] { return stopOf(w) == StopReason::None; }, 3000)) return false;
  QVector<double> q = w.jogPanel()->jointValues();
  const auto& l = w.robot()->joints[0].limits;
  q[0] = q[0] > 0.5 * (l.min + l.max) ? l.min + 0.1 : l.max - 0.1;
  w.jogPanel()->findChild<QComboBox*>(QStringLiteral("jogSpeed"))->setCurrentIndex(1);  // 5 %
  emit w.jogPanel()->moveRequested(q);
  return waitFor([&] { return w.engine()->moving(); }, 3000);
}

/// Stopped, and the arm stays where it stopped.
bool armStopped(MainWindow& w, QString& why) {
  if (!waitFor([&] { return stopOf(w) == StopReason::EStop; }, 2000)) {
    why = QStringLiteral("no E-stop: %1").arg(QString::fromLatin1(wb::engine::stopReasonName(stopOf(w))));
    return false;
  }
  QTest::qWait(120);  // the servo settles on the held command
  const double a = w.jogPanel()->jointValues().at(0);
  QTest::qWait(300);
  const double b = w.jogPanel()->jointValues().at(0);
  if (std::abs(b - a) > 2e-3) {
    why = QStringLiteral("J1 still moves after the stop: %1 -> %2 rad").arg(a).arg(b);
    return false;
  }
  return true;
}

QPoint centreOf(QWidget* b) { return b->mapToGlobal(b->rect().center()); }

}  // namespace

class TestOperatorSafety : public QObject {
  Q_OBJECT

  std::unique_ptr<MainWindow> w_;

  MainWindow& window() { return *w_; }

  /// `open` shows a modal dialog and returns when it has closed. While it is open: a click
  /// where the toolbar E-STOP is on the blocked main window does nothing (Qt drops it), the
  /// E-STOP twin over the dialog stops the move; a new move, then Esc stops it again (and
  /// closes the dialog).
  void stopUnder(const char* what, const std::function<void()>& open, bool checkBlocked = false) {
    MainWindow& w = window();
    QVERIFY2(startLongMove(w), what);
    QString failure;
    bool sawDialog = false;
    QTimer::singleShot(250, [&] {
      QWidget* modal = QApplication::activeModalWidget();
      if (!modal) {
        failure = QStringLiteral("no modal dialog");
        return;
      }
      sawDialog = true;
      const auto twins = w.stopGuard()->twinsOver(modal);
      if (twins.isEmpty()) failure = QStringLiteral("no E-STOP over the dialog");
      if (failure.isEmpty() && checkBlocked) {
        QWidget* bar = w.toolbarEStop();
        QTest::mouseClick(w.windowHandle(), Qt::LeftButton, {}, bar->mapTo(&w, bar->rect().center()));
        QTest::qWait(200);
        if (stopOf(w) != StopReason::None || !w.engine()->moving())
          failure = QStringLiteral("the blocked window took the click: the test cannot tell the twin's work");
      }
      if (failure.isEmpty()) {
        QPushButton* twin = twins.front();
        if (!QRect(twin->mapToGlobal(QPoint()), twin->size()).contains(centreOf(w.toolbarEStop())))
          failure = QStringLiteral("the twin is not where the toolbar E-STOP is");
        QTest::mouseClick(twin->windowHandle(), Qt::LeftButton, {}, twin->rect().center());
        if (failure.isEmpty() && !armStopped(w, failure)) failure.prepend(QStringLiteral("twin: "));
      }
      if (failure.isEmpty() && !startLongMove(w)) failure = QStringLiteral("no second move under the dialog");
      if (failure.isEmpty()) {
        QWidget* focus = QApplication::focusWidget();
        QTest::keyClick(focus && focus->window() == modal ? focus : modal, Qt::Key_Escape);
        if (!armStopped(w, failure)) failure.prepend(QStringLiteral("Esc: "));
      }
      QTimer::singleShot(800, modal, [&failure, modal] {
        if (modal->isVisible()) {
          if (failure.isEmpty()) failure = QStringLiteral("Esc did not close the dialog");
          modal->close();
        }
      });
    });
    open();
    QVERIFY2(sawDialog, what);
    QVERIFY2(failure.isEmpty(), qPrintable(QStringLiteral("%1: %2").arg(QLatin1String(what), failure)));
    QTest::qWait(50);
    QVERIFY2(QApplication::activeModalWidget() == nullptr, what);
  }

 private slots:
  void init() {
    w_ = std::make_unique<MainWindow>();
    QVERIFY(w_->loadRobot(QStringLiteral("rv2f")));
    w_->show();
    QVERIFY(QTest::qWaitForWindowExposed(w_.get()));
    w_->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(w_.get()));
    QVERIFY(w_->connectEngine(QStringLiteral("sim")));
    QTRY_VERIFY(w_->engine()->lastStatus().cycles > 20);
  }
  void cleanup() {
    w_->disconnectEngine();
    w_.reset();
  }

  void eStopAndEscStopAMoveUnderEveryDialog() {
    MainWindow& w = window();
    QAction* open = nullptr;
    for (QAction* a : w.findChildren<QAction*>())
      if (a->shortcut() == QKeySequence(QKeySequence::Open)) open = a;
    QVERIFY(open);
    stopUnder(
        "open robot file (Ctrl+O)", [open] { open->trigger(); }, true);
    stopUnder("record to (file dialog)", [&] { w.jogPanel()->findChild<QPushButton*>(QStringLiteral("record"))->click(); });
    QVERIFY(!w.engine()->recording());
    stopUnder("cannot load robot (message box)", [&] { w.loadRobot(QStringLiteral("/nonexistent/robot.json")); });
    stopUnder("switch the robot (question)", [&] { QVERIFY(!w.requestRobot(QStringLiteral("puma560"))); });
    QCOMPARE(QString::fromStdString(w.robot()->name), QStringLiteral("rv2f"));
    stopUnder("write outputs (confirmation)", [&] {
      w.ioPanel()->stageOutput(w.ioPanel()->window() + 1, true);
      QVERIFY(!w.ioPanel()->writeOutputs());
    });
    // A panel's export dialog (every panel's file dialogs go through the same helper).
    QPushButton* exportPlot = nullptr;
    for (auto* b : w.splineErrorPanel()->findChildren<QPushButton*>())
      if (b->text().startsWith(QStringLiteral("Export plot"))) exportPlot = b;
    QVERIFY(exportPlot);
    stopUnder("export plot (file dialog in a panel)", [exportPlot] { exportPlot->click(); });
    for (QAction* a : w.helpMenu()->actions()) {
      if (a->isSeparator()) continue;
      if (a->text().contains(QStringLiteral("manual"))) continue;  // may open a browser instead
      stopUnder(qPrintable(a->text()), [a] { a->trigger(); });
    }
  }

  void escStopsFromMenusPopupsTextFieldsAndDrags() {
    MainWindow& w = window();
    QString why;
    // An open menu.
    QVERIFY(startLongMove(w));
    w.viewMenu()->popup(w.mapToGlobal(QPoint(40, 40)));
    QTRY_VERIFY(w.viewMenu()->isVisible());
    QTest::keyClick(w.viewMenu(), Qt::Key_Escape);
    QVERIFY2(armStopped(w, why), qPrintable(why));
    // An open combo popup: Esc, then a click on the toolbar E-STOP's place while it grabs the mouse.
    auto* combo = w.findChild<QComboBox*>(QStringLiteral("robotSelector"));
    for (int pass = 0; pass < 2; ++pass) {
      QVERIFY(startLongMove(w));
      combo->showPopup();
      QTRY_VERIFY(QApplication::activePopupWidget() != nullptr);
      QWidget* popup = QApplication::activePopupWidget();
      if (pass == 0) QTest::keyClick(popup, Qt::Key_Escape);
      else QTest::mouseClick(popup->windowHandle(), Qt::LeftButton, {}, popup->mapFromGlobal(centreOf(w.toolbarEStop())));
      QVERIFY2(armStopped(w, why), qPrintable(QStringLiteral("combo pass %1: %2").arg(pass).arg(why)));
      combo->hidePopup();
    }
    // A text field with the focus.
    QVERIFY(startLongMove(w));
    w.raisePanel(QStringLiteral("trajectory"));
    QDoubleSpinBox* field = w.trajectoryPanel()->field(QStringLiteral("duration"));
    field->setFocus();
    QTRY_VERIFY(field->hasFocus());
    QTest::keyClick(field, Qt::Key_Escape);
    QVERIFY2(armStopped(w, why), qPrintable(why));
    // A drag in progress (a slider's handle held down).
    QVERIFY(startLongMove(w));
    QSlider* s = w.jointPanel()->slider(3);
    s->setSliderDown(true);
    QTest::keyClick(s, Qt::Key_Escape);
    s->setSliderDown(false);
    QVERIFY2(armStopped(w, why), qPrintable(why));
  }

  void aBlockedGuiThreadStopsGuiStartedMotion() {
    MainWindow& w = window();
    QCOMPARE(w.engine()->livenessTimeout(), 0.5);
    // Idle: a blocked GUI stops nothing.
    std::this_thread::sleep_for(std::chrono::milliseconds(900));
    QTest::qWait(100);
    QCOMPARE(stopOf(w), StopReason::None);
    // Moving: blocked for 0.9 s (> 0.5 s): the engine stops the move by itself.
    QVERIFY(startLongMove(w));
    std::this_thread::sleep_for(std::chrono::milliseconds(900));
    QTRY_COMPARE(stopOf(w), StopReason::GuiUnresponsive);
    QVERIFY(w.stopStatusLabel()->text().contains(QStringLiteral("stopped answering")));
    // Turned off: the same block does not stop it.
    w.engine()->setLivenessTimeout(0);
    QVERIFY(startLongMove(w));
    std::this_thread::sleep_for(std::chrono::milliseconds(900));
    QTest::qWait(100);
    QCOMPARE(stopOf(w), StopReason::None);
    QVERIFY(w.engine()->moving());
  }

  void theStoppedStateShowsEverywhereAndMotionControlsAreRefused() {
    MainWindow& w = window();
    auto* jog = w.jogPanel();
    w.explorerPanel()->setController(QStringLiteral("nmpc-lm"));  // the one that runs live
    QVERIFY(w.explorerPanel()->liveButton()->isEnabled());
    QVERIFY(w.trajectoryPanel()->study() != nullptr);
    QVERIFY(jog->runButton()->isEnabled());
    QVERIFY(jog->jogButton(0, true)->isEnabled());
    QVERIFY(w.stopStatusLabel()->isHidden());
    QVERIFY(w.armView()->stopBanner().isEmpty());
    QVERIFY(startLongMove(w));
    QTest::mouseClick(w.toolbarEStop(), Qt::LeftButton);
    QString why;
    QVERIFY2(armStopped(w, why), qPrintable(why));
    QTRY_VERIFY(!jog->jogButton(0, true)->isEnabled());
    // Everywhere: the 3D view's banner, the toolbar's reset, the status bar.
    QVERIFY(w.armView()->stopBanner().contains(QStringLiteral("STOPPED")));
    QVERIFY(w.stopStateButton()->isVisible());
    QVERIFY(w.stopStateButton()->text().contains(QStringLiteral("Reset")));
    QVERIFY(w.stopStateButton()->toolTip().contains(QStringLiteral("E-stop")));
    QVERIFY(w.stopStatusLabel()->isVisible());
    QVERIFY(w.stopStatusLabel()->text().contains(QStringLiteral("STOPPED")));
    // Every motion control refused, saying why.
    for (QWidget* c : std::initializer_list<QWidget*>{jog->jogButton(0, true), jog->jogButton(5, false),
                                                      jog->cartesianButton(2, true), jog->homeButton(), jog->runButton(),
                                                      w.jointPanel()->slider(3), w.jointPanel()->spinBox(3),
                                                      w.jointPanel()->homeButton(), w.explorerPanel()->liveButton()}) {
      QVERIFY2(!c->isEnabled(), qPrintable(c->objectName()));
      QVERIFY2(c->toolTip().contains(QStringLiteral("Stopped")),
               qPrintable(c->objectName() + QStringLiteral(": ") + c->toolTip()));
    }
    // J4 = 30 typed into its box changes nothing (the box takes no input).
    const double j4 = jog->jointValues().at(3);
    QTest::keyClicks(w.jointPanel()->spinBox(3), QStringLiteral("30"));
    QTest::keyClick(w.jointPanel()->spinBox(3), Qt::Key_Return);
    QTest::qWait(300);
    QCOMPARE(jog->jointValues().at(3), j4);
    // Reset from the toolbar: everything back.
    QTest::mouseClick(w.stopStateButton(), Qt::LeftButton);
    QTRY_COMPARE(stopOf(w), StopReason::None);
    QTRY_VERIFY(jog->jogButton(0, true)->isEnabled());
    QVERIFY(w.jointPanel()->slider(3)->isEnabled());
    QVERIFY(w.explorerPanel()->liveButton()->isEnabled());
    QVERIFY2(w.stopStatusLabel()->isHidden(), qPrintable(w.stopStatusLabel()->text()));
    QTRY_VERIFY(!w.stopStateButton()->isVisible());  // the toolbar lays out on its next event
    QVERIFY(w.armView()->stopBanner().isEmpty());
    const QByteArray shots = qgetenv("WB_SCREENSHOT_DIR");
    if (!shots.isEmpty()) {
      QVERIFY(startLongMove(w));
      w.eStopNow(QStringLiteral("E-STOP"));
      QTRY_VERIFY(w.stopStateButton()->isVisible());
      QTest::qWait(300);
      w.armView()->grabView();
      w.armView()->grabWithView(&w).save(QString::fromLocal8Bit(shots) + QStringLiteral("/stopped.png"));
    }
  }

  void aConnectedArmMovesOnlyOnAnExplicitAct() {
    MainWindow& w = window();
    w.raisePanel(QStringLiteral("joints"));
    QTest::qWait(100);
    QSlider* s = w.jointPanel()->slider(0);
    const double j1 = w.jogPanel()->jointValues().at(0);
    auto still = [&] {
      QTest::qWait(400);
      return std::abs(w.jogPanel()->jointValues().at(0) - j1) < 1e-4 && !w.engine()->moving();
    };
    // A click on the groove far from the handle.
    QTest::mouseClick(s, Qt::LeftButton, {}, QPoint(s->width() - 4, s->height() / 2));
    QVERIFY2(still(), "a groove click moved the arm");
    // Arrow keys on the focused slider.
    s->setFocus();
    for (int k = 0; k < 5; ++k) QTest::keyClick(s, Qt::Key_PageUp);
    for (int k = 0; k < 5; ++k) QTest::keyClick(s, Qt::Key_Right);
    QVERIFY2(still(), "keys moved the arm");
    // The wheel over the slider and over the spin box.
    for (QWidget* target : {static_cast<QWidget*>(s), static_cast<QWidget*>(w.jointPanel()->spinBox(0))}) {
      QWheelEvent wheel(QPointF(5, 5), target->mapToGlobal(QPoint(5, 5)), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                        Qt::NoScrollPhase, false);
      QApplication::sendEvent(target, &wheel);
    }
    QVERIFY2(still(), "the wheel moved the arm");
    // An explicit act: a typed value confirmed with Enter moves it (the check sees motion).
    QDoubleSpinBox* spin = w.jointPanel()->spinBox(0);
    spin->setFocus();
    spin->selectAll();
    QTest::keyClicks(spin, QStringLiteral("12"));
    QTest::qWait(300);
    QVERIFY2(std::abs(w.jogPanel()->jointValues().at(0) - j1) < 1e-4, "typing alone does not move");
    QTest::keyClick(spin, Qt::Key_Return);
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(w.jogPanel()->jointValues().at(0) - 12.0 * M_PI / 180) < 2e-3, 8000);
    // And dragging the handle, let go: moves there.
    s->setSliderDown(true);
    s->setValue(-150);
    QTest::qWait(300);
    QVERIFY2(std::abs(w.jogPanel()->jointValues().at(0) - 12.0 * M_PI / 180) < 2e-3, "no move while the handle is held");
    s->setSliderDown(false);
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(w.jogPanel()->jointValues().at(0) + 15.0 * M_PI / 180) < 2e-3, 8000);
  }

  void runTrajectoryRefusesWhileThePanelShowsAnError() {
    MainWindow& w = window();
    auto* jog = w.jogPanel();
    QVERIFY(jog->runButton()->isEnabled());
    w.trajectoryPanel()->knotCount()->setValue(1);  // refused by the study with a message
    QTRY_VERIFY(w.trajectoryPanel()->hasError());
    QVERIFY(!jog->runButton()->isEnabled());
    QVERIFY2(jog->runButton()->toolTip().contains(QStringLiteral("error")), qPrintable(jog->runButton()->toolTip()));
    const auto finished = w.engine()->lastStatus().motionsFinished;
    emit jog->runTrajectoryRequested();  // even if asked: refused with the reason
    QVERIFY(jog->findChild<QLabel*>(QStringLiteral("lastError"))->text().contains(QStringLiteral("refused")));
    QTest::qWait(300);
    QVERIFY(!w.engine()->moving());
    QCOMPARE(w.engine()->lastStatus().motionsFinished, finished);
    w.trajectoryPanel()->knotCount()->setValue(6);
    QTRY_VERIFY(!w.trajectoryPanel()->hasError());
    QVERIFY(jog->runButton()->isEnabled());
  }

  void playIsAGhostPreviewThatStopsAtTheEnd() {
    MainWindow& w = window();
    const QString pose = w.poseText();
    const QVector<double> joints = w.jointPanel()->jointValues();
    auto* speed = w.trajectoryPanel()->findChild<QDoubleSpinBox*>();
    Q_UNUSED(speed);
    w.trajectoryPanel()->setPlaying(true);
    QTRY_VERIFY(w.armView()->ghostShown());
    QVERIFY(w.armView()->findChild<QLabel*>(QStringLiteral("previewLabel"))->isVisible());
    QTest::qWait(300);
    QCOMPARE(w.poseText(), pose);
    QCOMPARE(w.jointPanel()->jointValues(), joints);
    QVERIFY(!w.engine()->moving());
    const double duration = w.trajectoryPanel()->study()->path->duration();
    QTRY_VERIFY_WITH_TIMEOUT(!w.trajectoryPanel()->playing(), static_cast<int>(duration / 0.25 * 1000) + 5000);
    QCOMPARE(w.trajectoryPanel()->scrubber()->value(), 1000);  // rests at the end
    QTRY_VERIFY_WITH_TIMEOUT(!w.armView()->ghostShown(), 5000);
  }

  void switchingTheRobotWhileConnectedAsksAndSaysItReHomes() {
    MainWindow& w = window();
    QString text;
    QTimer::singleShot(200, [&] {
      auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
      if (!box) return;
      text = box->text();
      box->button(QMessageBox::Yes)->click();
    });
    QVERIFY(w.requestRobot(QStringLiteral("puma560")));
    QVERIFY2(text.contains(QStringLiteral("re-homed")), qPrintable(text));
    QCOMPARE(QString::fromStdString(w.robot()->name), QStringLiteral("puma560"));
    QVERIFY(w.engine()->connected());
  }
};

WB_WIDGET_TEST_MAIN(TestOperatorSafety)
#include "test_operator_safety.moc"
