// SPDX-License-Identifier: Apache-2.0
// The panels' worker task (result or error handed back on the GUI thread, cancel, progress,
// destruction while running) and the engine handle's simulated-axis replacement with its
// rollback when the new model does not fit the running link.
#include <QSignalSpy>
#include <QTest>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "WidgetTestMain.hpp"
#include "WorkerTask.hpp"
#include "model/RobotLoader.hpp"
#include "qt/EngineController.hpp"

using wb::coreqt::EngineController;
using wb::widgets::WorkerTask;

class TestWorkerAndEngine : public QObject {
  Q_OBJECT
 private slots:
  void workRunsOffTheGuiThreadAndHandsItsResultBack() {
    WorkerTask task;
    QSignalSpy progressed(&task, &WorkerTask::progressed);
    std::thread::id worker, gui = std::this_thread::get_id(), doneOn;
    int result = 0;
    QString error = QStringLiteral("unset");
    QVERIFY(task.start(
        [&, p = task.progress()] {
          worker = std::this_thread::get_id();
          for (int k = 1; k <= 5; ++k) {
            *p = k / 5.0;
            std::this_thread::sleep_for(std::chrono::milliseconds(60));
          }
          result = 42;
        },
        [&](const QString& e) {
          doneOn = std::this_thread::get_id();
          error = e;
        }));
    QVERIFY(task.running());
    QVERIFY(!task.start([] {}, [](const QString&) {}));  // one at a time
    QTRY_VERIFY_WITH_TIMEOUT(!task.running(), 10000);
    QCOMPARE(result, 42);
    QVERIFY(error.isEmpty());
    QVERIFY(worker != gui);
    QVERIFY(doneOn == gui);
    QVERIFY(progressed.count() >= 2);
    QCOMPARE(progressed.last().at(0).toDouble(), 1.0);
  }

  void anExceptionBecomesTheErrorAndCancelIsSeen() {
    WorkerTask task;
    QString error;
    QVERIFY(task.start([] { throw std::runtime_error("orders too high"); }, [&](const QString& e) { error = e; }));
    QTRY_VERIFY_WITH_TIMEOUT(!task.running(), 10000);
    QCOMPARE(error, QStringLiteral("orders too high"));

    bool sawCancel = false;
    QVERIFY(task.start(
        [&, c = task.cancelFlag()] {
          while (!c->load()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
          sawCancel = true;
        },
        [](const QString&) {}));
    QVERIFY(!task.cancelRequested());
    task.cancel();
    QTRY_VERIFY_WITH_TIMEOUT(!task.running(), 10000);
    QVERIFY(sawCancel);
    QVERIFY(task.cancelRequested());
  }

  void destroyingARunningTaskCancelsAndJoinsWithoutCallingDone() {
    std::atomic<bool> finished{false};
    bool doneCalled = false;
    {
      WorkerTask task;
      QVERIFY(task.start(
          [&, c = task.cancelFlag()] {
            while (!c->load()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
            finished = true;
          },
          [&](const QString&) { doneCalled = true; }));
    }
    QVERIFY(finished.load());  // joined before the destructor returned
    QCoreApplication::processEvents();
    QVERIFY(!doneCalled);
  }

  void aSimulatedAxisIsReplacedAndRolledBackWhenTheLinkRefusesIt() {
    auto model = std::make_shared<const wb::model::RobotModel>(wb::model::loadRobot("rv2f"));
    EngineController e;
    wb::link::AxisResponse r;
    r.axis = 1;
    r.nNum = 2;
    r.nDen = 2;
    r.num[1] = 0.1;
    r.den[0] = 1;
    r.den[1] = -0.9;
    r.dt = 3.5e-3;
    r.source = "first";
    int reconnects = 0;
    auto reconnect = [&](QString& why) {
      ++reconnects;
      return e.connectLink(QStringLiteral("sim"), model, 3.5e-3, why);
    };
    QString error;
    // Not connected: kept for the next connection, nothing reconnected.
    QCOMPARE(e.applySimAxis(r, reconnect, error), EngineController::AxisApplied::FromNextConnection);
    QCOMPARE(reconnects, 0);
    QCOMPARE(e.simAxes().size(), std::size_t(1));
    QVERIFY2(e.connectLink(QStringLiteral("sim"), model, 3.5e-3, error), qPrintable(error));
    QVERIFY(e.linkName().contains(QStringLiteral("1 identified axes")));
    // The same axis again replaces it (not a second entry), and the running link takes it now.
    r.source = "second";
    QCOMPARE(e.applySimAxis(r, reconnect, error), EngineController::AxisApplied::Reconnected);
    QCOMPARE(reconnects, 1);
    QCOMPARE(e.simAxes().size(), std::size_t(1));
    QCOMPARE(e.simAxes()[0].source, std::string("second"));
    // A model of another sample time: the link refuses it, the previous axes come back and run.
    wb::link::AxisResponse slow = r;
    slow.axis = 3;
    slow.dt = 7.11e-3;
    QCOMPARE(e.applySimAxis(slow, reconnect, error), EngineController::AxisApplied::Refused);
    QVERIFY2(error.contains(QStringLiteral("sampled at")), qPrintable(error));
    QCOMPARE(reconnects, 3);  // the refused try and the one that brings the old axes back
    QCOMPARE(e.simAxes().size(), std::size_t(1));
    QCOMPARE(e.simAxes()[0].source, std::string("second"));
    QVERIFY(e.connected());
    QVERIFY(e.linkName().contains(QStringLiteral("1 identified axes")));
    e.disconnectLink();
  }
};

WB_WIDGET_TEST_MAIN(TestWorkerAndEngine)
#include "test_worker_and_engine.moc"
