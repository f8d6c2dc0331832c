// SPDX-License-Identifier: Apache-2.0
// The jog and jitter panels driving the engine on the simulated RV-2F through the real
// window: hold-to-move joint and Cartesian jog, the E-stop button and Esc key, reset,
// live jitter numbers and their export.
#include <QApplication>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QProcess>
#include <QSlider>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>

#include "ArmView.hpp"
#include "ControllerExplorerPanel.hpp"
#include "JitterPanel.hpp"
#include "control/ControllerComparison.hpp"
#include "TrajectoryPanel.hpp"
#include "JointPanel.hpp"
#include "JogPanel.hpp"
#include "MainWindow.hpp"
#include "WidgetTestMain.hpp"
#include "kinematics/ForwardKinematics.hpp"
#include "qt/EngineController.hpp"

using wb::app::MainWindow;

namespace {
double joint(MainWindow& w, int i) { return w.jogPanel()->jointValues().at(i); }
Eigen::Vector3d toolPosition(MainWindow& w) {
  const QVector<double> q = w.jogPanel()->jointValues();
  return wb::kinematics::toolPose(*w.robot(), Eigen::Map<const Eigen::VectorXd>(q.constData(), q.size())).p;
}
void hold(QPushButton* b, int ms) {
  QTest::mousePress(b, Qt::LeftButton);
  QTest::qWait(ms);
  QTest::mouseRelease(b, Qt::LeftButton);
}
}  // namespace

class TestJogPanel : public QObject {
  Q_OBJECT
 private slots:
  void jogsEStopsAndShowsJitter() {
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.connectEngine(QStringLiteral("sim")));
    auto* jog = w.jogPanel();
    QTRY_VERIFY(w.engine()->lastStatus().cycles > 20);
    QCOMPARE(jog->connectButton()->text(), QStringLiteral("Disconnect"));
    QVERIFY(jog->stateLabel()->text().contains(QStringLiteral("cycle")));

    // Hold J1 + for 0.6 s at 10 % of 300 deg/s: about 18 deg (0.31 rad).
    const double j1 = joint(w, 0);
    hold(jog->jogButton(0, true), 600);
    QTest::qWait(300);
    const double moved = joint(w, 0) - j1;
    QVERIFY2(moved > 0.15 && moved < 0.8, qPrintable(QString::number(moved)));  // wide: a busy CI machine holds longer
    QCOMPARE(jog->speedFraction(), 0.1);

    // Cartesian +x in the base frame moves the tool along x.
    const Eigen::Vector3d p0 = toolPosition(w);
    hold(jog->cartesianButton(0, true), 500);
    QTest::qWait(300);
    const Eigen::Vector3d dp = toolPosition(w) - p0;
    QVERIFY2(dp.x() > 0.005 && std::abs(dp.y()) < 0.003 && std::abs(dp.z()) < 0.003,
             qPrintable(QStringLiteral("%1 %2 %3").arg(dp.x()).arg(dp.y()).arg(dp.z())));

    // E-stop while jogging: motion stops, the reason is shown, jogging is refused.
    QTest::mousePress(jog->jogButton(1, false), Qt::LeftButton);
    QTest::qWait(200);
    QTest::mouseClick(jog->eStopButton(), Qt::LeftButton);
    QTRY_VERIFY(jog->stopText().contains(QStringLiteral("E-stop")));
    QTest::qWait(150);
    const double frozen = joint(w, 1);
    QTest::qWait(400);
    QVERIFY(std::abs(joint(w, 1) - frozen) < 1e-3);
    QTest::mouseRelease(jog->jogButton(1, false), Qt::LeftButton);
    QVERIFY(jog->resetButton()->isEnabled());
    hold(jog->jogButton(0, true), 300);
    QTest::qWait(200);
    QVERIFY(std::abs(joint(w, 1) - frozen) < 1e-3);

    // Reset, then the Esc key stops it again.
    QTest::mouseClick(jog->resetButton(), Qt::LeftButton);
    QTRY_VERIFY(jog->stopText().isEmpty());
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    QTest::keyClick(QApplication::focusWidget() ? QApplication::focusWidget() : static_cast<QWidget*>(&w), Qt::Key_Escape);
    QTRY_VERIFY(jog->stopText().contains(QStringLiteral("E-stop")));
    QTest::mouseClick(jog->resetButton(), Qt::LeftButton);
    QTRY_VERIFY(jog->stopText().isEmpty());

    // Home moves to the ready pose.
    QTest::mouseClick(jog->homeButton(), Qt::LeftButton);
    const Eigen::VectorXd ready = w.robot()->readyPose();
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(joint(w, 0) - ready[0]) < 2e-3 && std::abs(joint(w, 1) - ready[1]) < 2e-3, 8000);

    // The jitter panel shows live numbers and exports them.
    auto* jit = w.jitterPanel();
    QTRY_VERIFY(jit->pointCount() > 200);
    QVERIFY(jit->plottedPoints() > 0);
    QVERIFY(jit->wakeStats().count() > 200);
    QVERIFY(jit->table()->item(3, 0)->text() != QStringLiteral("-"));  // p99 of the wake latency
    QTemporaryDir dir;
    for (const char* ext : {"png", "svg", "pdf"}) {
      const QString f = dir.filePath(QStringLiteral("jitter.") + QLatin1String(ext));
      QVERIFY2(jit->exportPlot(f), ext);
      QVERIFY(QFileInfo(f).size() > 1000);
    }
    QVERIFY(!jit->exportPlot(dir.filePath(QStringLiteral("jitter.bmp"))));
    QVERIFY(jit->exportCsv(dir.filePath(QStringLiteral("jitter.csv"))));
    QFile csv(dir.filePath(QStringLiteral("jitter.csv")));
    QVERIFY(csv.open(QIODevice::ReadOnly));
    QVERIFY(csv.readLine().startsWith("t_s,wake_latency_us"));

    w.disconnectEngine();
    QCOMPARE(jog->connectButton()->text(), QStringLiteral("Connect"));
    QVERIFY(!jog->jogButton(0, true)->isEnabled());
  }

  void jogsAnArmBehindMelfaSim() {
    QProcess sim;
    sim.start(QStringLiteral(WB_MELFA_SIM), {QStringLiteral("--port"), QStringLiteral("0")});
    QVERIFY(sim.waitForStarted(5000));
    QVERIFY(sim.waitForReadyRead(5000));
    const QString line = QString::fromLocal8Bit(sim.readLine());  // "melfa-sim: listening on 127.0.0.1:PORT (...)"
    const int at = line.indexOf(QStringLiteral("127.0.0.1:"));
    QVERIFY2(at >= 0, qPrintable(line));
    const QString address = line.mid(at).section(QLatin1Char(' '), 0, 0);
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.connectEngine(QStringLiteral("melfa://") + address));
    QCOMPARE(w.engine()->linkName(), QStringLiteral("melfa://") + address);
    QTRY_VERIFY(w.engine()->lastStatus().cycles > 20);
    const double j1 = joint(w, 0);
    hold(w.jogPanel()->jogButton(0, false), 500);
    QTest::qWait(300);
    QVERIFY2(j1 - joint(w, 0) > 0.1, qPrintable(QString::number(j1 - joint(w, 0))));
    // Step mode: one click, one step of 5 degrees.
    w.jogPanel()->findChild<QCheckBox*>(QStringLiteral("stepMode"))->setChecked(true);
    w.jogPanel()->findChild<QDoubleSpinBox*>()->setValue(5.0);
    const double j2 = joint(w, 1);
    QTest::mouseClick(w.jogPanel()->jogButton(1, true), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(joint(w, 1) - (j2 + 5.0 * M_PI / 180)) < 2e-3, 5000);
    QCOMPARE(w.engine()->lastStatus().stop, wb::engine::StopReason::None);
    QCOMPARE(w.engine()->lastStatus().rejected, 0u);
    w.disconnectEngine();
    sim.terminate();
    QVERIFY(sim.waitForFinished(5000));
  }

  void runsTheTrajectoryPanelsTrajectory() {
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.connectEngine(QStringLiteral("sim")));
    QTRY_VERIFY(w.trajectoryPanel()->currentTrajectory() != nullptr);
    QTRY_VERIFY(w.jogPanel()->runButton()->isEnabled());
    const auto traj = w.trajectoryPanel()->currentTrajectory();
    QTest::mouseClick(w.jogPanel()->runButton(), Qt::LeftButton);
    // The move to the start plus the trajectory; then the arm rests at its end.
    QTRY_VERIFY_WITH_TIMEOUT(w.engine()->lastStatus().motionsFinished == 1, 15000);
    Eigen::VectorXd end(6), qd(6), qdd(6);
    traj->evaluate(traj->endTime(), end, qd, qdd);
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(joint(w, 0) - end[0]) < 2e-3 && std::abs(joint(w, 2) - end[2]) < 2e-3, 3000);
    QCOMPARE(w.engine()->lastStatus().stop, wb::engine::StopReason::None);
  }

  void aJointSliderMovesTheConnectedArm() {
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.connectEngine(QStringLiteral("sim")));
    QTRY_VERIFY(w.engine()->lastStatus().cycles > 10);
    QSlider* s = w.jointPanel()->slider(0);
    s->setSliderDown(true);  // the handle dragged to J1 = -30 deg and let go: a move, not a jump
    s->setValue(-300);
    s->setSliderDown(false);
    QTRY_VERIFY_WITH_TIMEOUT(std::abs(joint(w, 0) + 30.0 * M_PI / 180) < 2e-3, 5000);
    QCOMPARE(w.engine()->lastStatus().stop, wb::engine::StopReason::None);
  }

  void runsTheNmpcLiveFromTheControllerExplorer() {
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto* ex = w.explorerPanel();
    ex->setController(QStringLiteral("nmpc-lm"));
    QVERIFY2(!ex->liveButton()->isEnabled(), "no engine yet");
    QVERIFY(w.connectEngine(QStringLiteral("sim")));
    QTRY_VERIFY(w.engine()->lastStatus().cycles > 10);
    QVERIFY(ex->liveButton()->isEnabled());
    ex->addSphere(0.0, 0.0, 2.0, 0.1);  // well clear of the arm; drawn in the 3D view
    QCOMPARE(w.armView()->obstacleCount(), 1);
    const QVector<double> q0 = w.jogPanel()->jointValues();
    const Eigen::VectorXd start = Eigen::Map<const Eigen::VectorXd>(q0.constData(), q0.size());
    const Eigen::VectorXd goal = wb::control::sweepTarget(*w.robot(), start);
    const auto finished = w.engine()->lastStatus().motionsFinished;
    QTest::mouseClick(ex->liveButton(), Qt::LeftButton);
    QTRY_VERIFY(QString::fromLatin1(w.engine()->lastStatus().controller) == QLatin1String("nmpc-lm"));
    QTRY_VERIFY_WITH_TIMEOUT(w.engine()->lastStatus().motionsFinished == finished + 1, 20000);
    for (int i = 0; i < 6; ++i)
      QVERIFY2(std::abs(joint(w, i) - goal[i]) < 0.03,
               qPrintable(QStringLiteral("joint %1: %2 vs %3").arg(i + 1).arg(joint(w, i)).arg(goal[i])));
    QCOMPARE(w.engine()->lastStatus().stop, wb::engine::StopReason::None);
    ex->addSphere(0.3, 0.25, 0.3, 0.05);  // one in view, for a look
    QCOMPARE(w.armView()->obstacleCount(), 2);
    const QByteArray shots = qgetenv("WB_SCREENSHOT_DIR");
    if (!shots.isEmpty()) w.armView()->grabView().save(QString::fromLocal8Bit(shots) + QStringLiteral("/obstacles-3d.png"));
  }

  void theFullHorizonMpcRunsLiveAndDrawsItsPlan() {
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto* ex = w.explorerPanel();
    ex->setController(QStringLiteral("nmpc-ddp"));
    QVERIFY(w.connectEngine(QStringLiteral("sim")));
    QTRY_VERIFY(w.engine()->lastStatus().cycles > 10);
    QVERIFY(!w.armView()->plannedPathShown());
    QTest::mouseClick(ex->liveButton(), Qt::LeftButton);
    QTRY_VERIFY(QString::fromLatin1(w.engine()->lastStatus().controller) == QLatin1String("nmpc-ddp"));
    QTRY_VERIFY_WITH_TIMEOUT(w.armView()->plannedPathShown(), 5000);  // the plan, drawn as it replans
    const QByteArray shots = qgetenv("WB_SCREENSHOT_DIR");
    if (!shots.isEmpty()) {
      QTest::qWait(450);  // mid-sweep, where the plan is long enough to see
      w.armView()->grabView().save(QString::fromLocal8Bit(shots) + QStringLiteral("/mpc-plan.png"));
    }
    QTest::mouseClick(w.jogPanel()->eStopButton(), Qt::LeftButton);
    QTRY_VERIFY(w.engine()->lastStatus().stop != wb::engine::StopReason::None);
    QTRY_VERIFY2(!w.armView()->plannedPathShown(), "a stopped arm plans nothing");
  }

  void aBadControllerAddressIsAClearMessage() {
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    QVERIFY(!w.connectEngine(QStringLiteral("melfa://nowhere.invalid:10000")));
    QVERIFY(!w.engine()->connected());
    QVERIFY(w.jogPanel()->findChild<QLabel*>(QStringLiteral("lastError"))->text().contains(QStringLiteral("unknown host")));
  }
};

WB_WIDGET_TEST_MAIN(TestJogPanel)
#include "test_jog_panel.moc"
