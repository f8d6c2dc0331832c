// SPDX-License-Identifier: Apache-2.0
// The Program panel through the real window on the simulated RV-2F: three points taught by
// jogging, the program run (the move to the first point offered and accepted) to its end at
// the last point; undo and redo; a problem row shown red; E-STOP ends a running program; the
// plan drawn in the 3D view.
#include <QApplication>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QTest>
#include <QTreeWidget>
#include <QUndoStack>

#include "ArmView.hpp"
#include "DialogAnswers.hpp"
#include "JogPanel.hpp"
#include "MainWindow.hpp"
#include "ProgramBridge.hpp"
#include "ProgramPanel.hpp"
#include "WidgetTestMain.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "qt/EngineController.hpp"

using wb::app::MainWindow;
using wb::program::RunState;

namespace {
void hold(QPushButton* b, int ms) {
  QTest::mousePress(b, Qt::LeftButton);
  QTest::qWait(ms);
  QTest::mouseRelease(b, Qt::LeftButton);
}
Eigen::Vector3d tool(const MainWindow& w, const QVector<double>& q) {
  return wb::kinematics::toolPose(*w.robot(), Eigen::Map<const Eigen::VectorXd>(q.constData(), q.size())).p;
}

// The window on the RV-2F with the engine running on the simulated arm (QVERIFY: check
// currentTestFailed() after it).
void startOnSimulatedArm(MainWindow& w) {
  QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
  w.show();
  QVERIFY(QTest::qWaitForWindowExposed(&w));
  QVERIFY(w.connectEngine(QStringLiteral("sim")));
  QTRY_VERIFY(w.engine()->lastStatus().cycles > 20);
}
}  // namespace

class TestProgramPanel : public QObject {
  Q_OBJECT
 private slots:
  void teachThreePointsByJoggingAndRunThem() {
    MainWindow w;
    startOnSimulatedArm(w);
    if (QTest::currentTestFailed()) return;
    auto* panel = w.programPanel();
    auto* jog = w.jogPanel();

    // P1 where the arm starts, P2 after jogging J1, P3 (a pose) after jogging J2 and J3.
    QTRY_VERIFY(panel->findChild<QPushButton*>(QStringLiteral("programTeachJoints"))->isEnabled());
    QTest::mouseClick(panel->findChild<QPushButton*>(QStringLiteral("programTeachJoints")), Qt::LeftButton);
    hold(jog->jogButton(0, true), 500);
    QTest::qWait(400);
    QTest::mouseClick(panel->findChild<QPushButton*>(QStringLiteral("programTeachJoints")), Qt::LeftButton);
    hold(jog->jogButton(1, true), 400);
    hold(jog->jogButton(2, false), 300);
    QTest::qWait(400);
    const QVector<double> p3 = jog->jointValues();
    QTest::mouseClick(panel->findChild<QPushButton*>(QStringLiteral("programTeachPose")), Qt::LeftButton);
    QCOMPARE(panel->program().points.size(), std::size_t{3});
    QCOMPARE(panel->program().steps.size(), std::size_t{3});
    QCOMPARE(panel->program().points[2].kind, wb::program::Point::Kind::Cartesian);
    const double j1 = panel->program().points[1].q[0] - panel->program().points[0].q[0];
    QVERIFY2(j1 > 0.05, qPrintable(QString::number(j1)));  // the jog moved J1 between P1 and P2
    // The second and third moves are linear ones (edited as an operator would: Edit, but in code).
    {
      wb::program::Program p = panel->program();
      p.steps[2].kind = wb::program::Step::Kind::MoveLinear;
      p.steps[2].speedMps = 0.15;
      panel->setProgram(p);
    }
    QTRY_VERIFY(panel->plan() && panel->plan()->ok());
    QTRY_VERIFY(w.armView()->programPathShown());
    QTRY_COMPARE(w.armView()->programPointCount(), 3);
    QVERIFY(panel->summaryLabel()->text().contains(QStringLiteral("cycle time")));

    // Run: the arm is at P3, the program starts at P1: the move there is offered, and taken.
    QString question;
    answerNextQuestion(QMessageBox::Yes, &question);
    QVERIFY(panel->runButton()->isEnabled());
    QTest::mouseClick(panel->runButton(), Qt::LeftButton);
    QTRY_VERIFY(!question.isEmpty());
    QVERIFY2(question.contains(QStringLiteral("P1")), qPrintable(question));
    QTRY_VERIFY(panel->runner());
    QTRY_VERIFY_WITH_TIMEOUT(panel->highlightedStep() >= 0, 5000);
    QTRY_COMPARE_WITH_TIMEOUT(panel->runner()->state(), RunState::Done, 30000);
    QTRY_VERIFY(panel->stateLabel()->text().startsWith(QStringLiteral("Done")));
    // It ends at the last point: the tool where P3 was taught.
    QTest::qWait(300);
    const double off = (tool(w, jog->jointValues()) - tool(w, p3)).norm();
    QVERIFY2(off < 1e-4, qPrintable(QString::number(off)));
    QCOMPARE(w.engine()->lastStatus().stop, wb::engine::StopReason::None);

    // A row dragged to the top (what a drop does to the tree) reorders the steps; undo puts it back.
    {
      auto* tree = panel->stepsTree();
      const std::string last = panel->program().steps[2].to;
      QTreeWidgetItem* it = tree->takeTopLevelItem(2);
      tree->insertTopLevelItem(0, it);
      QTRY_COMPARE(panel->program().steps[0].to, last);
      QCOMPARE(panel->undoStack()->undoText(), QStringLiteral("Reorder steps"));
      panel->undoStack()->undo();
      QCOMPARE(panel->program().steps[2].to, last);
    }
    // Undo takes the edit back, redo brings it again.
    QCOMPARE(panel->program().steps[2].kind, wb::program::Step::Kind::MoveLinear);
    panel->undoStack()->undo();
    QCOMPARE(panel->program().steps[2].kind, wb::program::Step::Kind::MoveJoint);
    panel->undoStack()->redo();
    QCOMPARE(panel->program().steps[2].kind, wb::program::Step::Kind::MoveLinear);
  }

  void problemsAreRedAndEStopEndsARunningProgram() {
    MainWindow w;
    startOnSimulatedArm(w);
    if (QTest::currentTestFailed()) return;
    auto* panel = w.programPanel();
    QString err;
    QVERIFY2(panel->openFile(QStringLiteral(WB_RESOURCE_DIR "/programs/rv2f-pick-and-place.wbprog.json"), err), qPrintable(err));
    QTRY_VERIFY(panel->plan() && panel->plan()->ok());
    QVERIFY(!panel->modified());

    // A point out of reach: its step's row turns red with the reason, Run is refused.
    wb::program::Program bad = panel->program();
    bad.points[2].xyz = {1.5, 0, 0.3};
    panel->setProgram(bad);
    QTRY_VERIFY(panel->plan() && !panel->plan()->ok());
    QTRY_VERIFY(!panel->runButton()->isEnabled());
    auto* row = panel->stepsTree()->topLevelItem(2);
    QVERIFY(row->text(6).contains(QStringLiteral("out of reach")));
    QVERIFY(row->background(0).color() != panel->stepsTree()->topLevelItem(0)->background(0).color());
    QVERIFY(panel->summaryLabel()->text().contains(QStringLiteral("problem")));
    panel->undoStack()->undo();
    QTRY_VERIFY(panel->plan()->ok());

    // Run without the question (the bridge's own call), then E-STOP mid-way.
    QString why;
    QVERIFY2(w.programs()->run(w.jogPanel()->jointValues(), false, false, why), qPrintable(why));
    QTRY_VERIFY_WITH_TIMEOUT(panel->runner() && panel->runner()->state() == RunState::Running, 3000);
    QTest::qWait(800);
    QTest::keyClick(panel->stepsTree(), Qt::Key_Escape);  // Esc stops whatever has focus
    QTRY_VERIFY(w.engine()->stopped());
    QTRY_VERIFY(!panel->runner());
    QVERIFY2(panel->stateLabel()->text().startsWith(QStringLiteral("Ended at")), qPrintable(panel->stateLabel()->text()));
    QVERIFY(!panel->runButton()->isEnabled());  // not until the stop is reset
  }
};

WB_WIDGET_TEST_MAIN(TestProgramPanel)
#include "test_program_panel.moc"
