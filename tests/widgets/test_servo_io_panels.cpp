// SPDX-License-Identifier: Apache-2.0
// The servo monitor and I/O panels in the main window against melfa-sim: slot types reach
// the controller, a jog shows on the currents, the trigger captures it, cursors read it,
// the frame exports; outputs change only after confirmation and come back on the loop-back
// inputs. Also the scope's acquisition on a known signal, and bad I/O name files.
// WB_SCREENSHOT_DIR, when set, receives PNGs of both panels.
#include <QComboBox>
#include <QDir>
#include <QSignalSpy>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QProcess>
#include <QPushButton>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "IoPanel.hpp"

Q_DECLARE_METATYPE(wb::link::MonitorTypes)
#include "JogPanel.hpp"
#include "MainWindow.hpp"
#include "ScopeCapture.hpp"
#include "ServoMonitorPanel.hpp"
#include "WidgetTestMain.hpp"
#include "qt/EngineController.hpp"

using wb::app::MainWindow;
using namespace wb;
using namespace wb::widgets;

namespace {
void shoot(QWidget* w, const char* name) {
  const QByteArray dir = qgetenv("WB_SCREENSHOT_DIR");
  if (!dir.isEmpty()) w->grab().save(QString::fromLocal8Bit(dir) + QLatin1Char('/') + QLatin1String(name));
}
link::MonitorValues sine(double t, double f) {
  link::MonitorValues m{};
  m[0].type = link::melfa::kCmdCurrent;
  m[0].v[0] = std::sin(2 * M_PI * f * t);
  return m;
}

/// melfa-sim on a free port; the address it printed.
struct Sim {
  QProcess p;
  QString address;
  bool start() {
    p.start(QStringLiteral(WB_MELFA_SIM), {QStringLiteral("--port"), QStringLiteral("0")});
    if (!p.waitForStarted(5000) || !p.waitForReadyRead(5000)) return false;
    const QString line = QString::fromLocal8Bit(p.readLine());
    const int at = line.indexOf(QStringLiteral("127.0.0.1:"));
    if (at < 0) return false;
    address = line.mid(at).section(QLatin1Char(' '), 0, 0);
    return true;
  }
  ~Sim() {
    p.terminate();
    p.waitForFinished(5000);
  }
};
}  // namespace

class TestServoIoPanels : public QObject {
  Q_OBJECT
 private slots:
  void scopeTriggersOnAKnownSignal() {
    ScopeCapture s;
    ScopeSettings set;
    set.mode = ScopeMode::Normal;
    set.window = 0.5;
    set.level = 0.5;
    set.preTrigger = 0.2;
    s.setSettings(set);
    const double dt = 3.5e-3, f = 1.0;  // sin crosses 0.5 rising at t = 1/12 s + k
    for (double t = 0; t < 2.5; t += dt) s.add(t, sine(t, f));
    QVERIFY(s.frameTriggered());
    QCOMPARE(s.triggers(), 3u);  // 1/12, 1 + 1/12 and 2 + 1/12 s
    // The last complete frame is the one at 2 + 1/12 s; the crossing is interpolated.
    QVERIFY2(std::abs(s.frameTriggerTime() - (2 + 1.0 / 12)) < 1e-4, qPrintable(QString::number(s.frameTriggerTime(), 'g', 10)));
    const auto& fr = s.frame();
    QVERIFY(std::abs(fr.front().t + 0.1) < dt);
    QVERIFY(std::abs(fr.back().t - 0.4) < dt);
    // Around t = 0 the signal passes the level going up.
    for (const auto& p : fr) {
      if (p.t < -dt && p.t > -0.05) QVERIFY(p.v[0][0] < 0.5);
      if (p.t > dt && p.t < 0.05) QVERIFY(p.v[0][0] > 0.5);
    }
    // Falling edge: crossings at 5/12 s + k.
    set.edge = ScopeEdge::Falling;
    set.mode = ScopeMode::Single;
    s.setSettings(set);
    s.clear();
    for (double t = 0; t < 3; t += dt) s.add(t, sine(t, f));
    QVERIFY(s.stopped());
    QCOMPARE(s.triggers(), 1u);
    QVERIFY(std::abs(s.frameTriggerTime() - 5.0 / 12) < 1e-4);
    // Freeze holds the frame; roll shows the newest window.
    set.mode = ScopeMode::Roll;
    s.setSettings(set);
    s.add(3.0, sine(3.0, f));
    const auto serial = s.frameSerial();
    s.setFrozen(true);
    for (double t = 3 + dt; t < 3.5; t += dt) s.add(t, sine(t, f));
    QCOMPARE(s.frameSerial(), serial);
    s.setFrozen(false);
    s.add(3.6, sine(3.6, f));
    QVERIFY(s.frameSerial() != serial);
    QVERIFY(std::abs(s.frame().back().t - 3.6) < 1e-12);
    QVERIFY(s.frame().front().t >= 3.6 - 0.5 - 1e-12);
    // Auto without a trigger rolls.
    set.mode = ScopeMode::Auto;
    set.level = 5;  // never reached
    s.setSettings(set);
    s.clear();
    for (double t = 0; t < 1.5; t += dt) s.add(t, sine(t, f));
    QVERIFY(!s.frameTriggered());
    QVERIFY(!s.frame().empty());
  }

  void servoMonitorShowsAJogBehindMelfaSim() {
    Sim sim;
    QVERIFY(sim.start());
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.raisePanel(QStringLiteral("servo"));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.resize(1500, 950);
    ServoMonitorPanel* p = w.servoMonitorPanel();
    qRegisterMetaType<link::MonitorTypes>();
    QSignalSpy typesSpy(p, &ServoMonitorPanel::monitorTypesChanged);
    QVERIFY(w.connectEngine(QStringLiteral("melfa://") + sim.address));
    QTRY_VERIFY(w.engine()->lastStatus().cycles > 20);
    // The default slots come back from the controller.
    QTRY_COMPARE(p->capture().types()[0], static_cast<std::uint16_t>(link::melfa::kCmdCurrent));
    QCOMPARE(p->capture().types()[1], static_cast<std::uint16_t>(link::melfa::kFbCurrent));
    QCOMPARE(p->capture().types()[2], static_cast<std::uint16_t>(link::melfa::kFbPulse));
    // Trigger on J1's commanded current rising through 3 % (the jog's acceleration), then jog J1.
    ScopeSettings s;
    s.mode = ScopeMode::Single;
    s.window = 1.0;
    s.preTrigger = 0.2;
    s.triggerSlot = 0;
    s.triggerAxis = 0;
    s.level = 3;
    p->setSettings(s);
    p->setChannelShown(0, 0, true);
    p->setChannelShown(1, 0, true);
    w.jogPanel()->findChild<QComboBox*>(QStringLiteral("jogSpeed"))->setCurrentIndex(4);  // 50 %
    const double j1 = w.jogPanel()->jointValues().at(0);
    QTest::mousePress(w.jogPanel()->jogButton(0, true), Qt::LeftButton);
    QTest::qWait(600);
    QTest::mouseRelease(w.jogPanel()->jogButton(0, true), Qt::LeftButton);
    QTRY_VERIFY2_WITH_TIMEOUT(p->capture().stopped(),
                              qPrintable(p->findChild<QLabel*>(QStringLiteral("scopeState"))->text() +
                                         QStringLiteral(" J1 moved %1 rad").arg(w.jogPanel()->jointValues().at(0) - j1)),
                              5000);
    QVERIFY(p->capture().frameTriggered());
    QVERIFY(p->curveCount() >= 2);
    // Just after the trigger the commanded current is above the level, and the delivered one
    // follows it (same sign).
    const auto& fr = p->capture().frame();
    int after = 0;
    for (const auto& pt : fr)
      if (pt.t > 0.01 && pt.t < 0.05) {
        ++after;
        QVERIFY2(pt.v[0][0] >= 3, qPrintable(QString::number(pt.v[0][0])));
        QVERIFY(pt.v[1][0] > 0);
      }
    QVERIFY(after >= 5);
    // Cursors: at the trigger and 100 ms later.
    p->setCursor(0, 0.0);
    p->setCursor(1, 0.1);
    // The readout snaps to the nearest cycles (3.5 ms apart).
    const QString text = p->cursorText();
    const int at = text.indexOf(QStringLiteral("Δt = "));
    QVERIFY2(at >= 0, qPrintable(text));
    const double dtMs = text.mid(at + 5).section(QLatin1Char(' '), 0, 0).toDouble();
    QVERIFY2(std::abs(dtMs - 100) <= 3.6, qPrintable(text));
    QVERIFY(p->cursorText().contains(QStringLiteral("J1 CMDCUR")));
    // Another slot type goes to the controller.
    typesSpy.clear();
    p->findChild<QComboBox*>(QStringLiteral("slotType3"))->setCurrentIndex(link::melfa::kFbJoint);
    QCOMPARE(typesSpy.count(), 1);
    QTRY_COMPARE(p->capture().types()[2], static_cast<std::uint16_t>(link::melfa::kFbJoint));
    // Export.
    QTemporaryDir dir;
    for (const char* f : {"scope.png", "scope.svg", "scope.pdf"}) {
      QVERIFY(p->exportPlot(dir.filePath(QLatin1String(f))));
      QVERIFY(QFileInfo(dir.filePath(QLatin1String(f))).size() > 1000);
    }
    QVERIFY(!p->exportPlot(dir.filePath(QStringLiteral("scope.bmp"))));
    QVERIFY(p->exportCsv(dir.filePath(QStringLiteral("scope.csv"))));
    QFile csv(dir.filePath(QStringLiteral("scope.csv")));
    QVERIFY(csv.open(QIODevice::ReadOnly));
    const QString header = QString::fromUtf8(csv.readLine());
    QVERIFY2(header.startsWith(QStringLiteral("t_from_trigger_s,slot1_J1_CMDCUR_pct")), qPrintable(header));
    int rows = 0;
    while (!csv.readLine().isEmpty()) ++rows;
    QCOMPARE(rows, static_cast<int>(fr.size()));
    shoot(&w, "servo-monitor.png");
    w.disconnectEngine();
  }

  void outputsChangeOnlyAfterConfirmation() {
    Sim sim;
    QVERIFY(sim.start());
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.raisePanel(QStringLiteral("io"));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.resize(1500, 950);
    IoPanel* io = w.ioPanel();
    QCOMPARE(io->names().outputs.value(0), QStringLiteral("gripper close"));  // shipped names loaded
    QVERIFY(!io->writeOutputs());                                             // not connected
    QVERIFY(w.connectEngine(QStringLiteral("melfa://") + sim.address));
    QTRY_VERIFY(io->state().inputsValid && io->state().outputsValid);
    QCOMPARE(io->state().inputs & 0x0B, 0x0B);  // servo on, operation enabled, door closed
    QCOMPARE(io->state().outputs, 0);
    QCOMPARE(io->table()->item(0, 2)->text(), QStringLiteral("1"));
    // Nothing staged: nothing to write.
    QVERIFY(!io->writeOutputs());
    // Declined: nothing written.
    io->stageOutput(1, true);
    QString asked;
    io->setConfirm([&](const QString& changes) {
      asked = changes;
      return false;
    });
    QVERIFY(!io->writeOutputs());
    QVERIFY2(asked.contains(QStringLiteral("output 1 (gripper open): 0 → 1")), qPrintable(asked));
    QTest::qWait(200);
    QCOMPARE(io->state().outputs, 0);
    QCOMPARE(io->state().writeId, 0u);
    // Confirmed: written once, read back.
    io->setConfirm([](const QString&) { return true; });
    QVERIFY(io->writeOutputs());
    QTRY_COMPARE(io->state().write, link::IoWriteState::Confirmed);
    QTRY_COMPARE(io->state().outputs, 0x0002);
    QVERIFY2(io->statusText().contains(QStringLiteral("confirmed")), qPrintable(io->statusText()));
    // The loop-back harness shows it on input 17.
    io->setWindow(16);
    QTRY_VERIFY(io->state().window == 16 && io->state().inputsValid);
    QTRY_COMPARE(io->state().inputs & 0x0002, 0x0002);
    QCOMPARE(io->table()->item(1, 0)->text(), QStringLiteral("17"));
    QCOMPARE(io->table()->item(1, 1)->text(), QStringLiteral("loop-back of output 1"));
    io->setWindow(0);
    QTRY_VERIFY(io->state().window == 0 && io->state().outputsValid);
    shoot(&w, "io.png");
    w.disconnectEngine();
    QVERIFY(!io->writeOutputs());
  }

  void badNameFilesAreNamedAndChangeNothing() {
    IoPanel io;
    QString err;
    QVERIFY(io.loadNames(QStringLiteral(WB_RESOURCE_DIR "/io/melfa-sim.json"), err));
    const auto before = io.names().inputs;
    QTemporaryDir dir;
    auto write = [&](const char* name, const char* text) {
      QFile f(dir.filePath(QLatin1String(name)));
      f.open(QIODevice::WriteOnly);
      f.write(text);
      return dir.filePath(QLatin1String(name));
    };
    struct Case {
      const char* file;
      const char* text;
      const char* says;
    } cases[] = {
        {"broken.json", "{\"inputs\": {", "not valid JSON"},
        {"array.json", "[1, 2]", "expected an object"},
        {"section.json", "{\"inputs\": [1]}", "\"inputs\" must be an object"},
        {"bit.json", "{\"outputs\": {\"x\": \"lamp\"}}", "outputs.\"x\": a bit number"},
        {"name.json", "{\"outputs\": {\"3\": 7}}", "outputs.\"3\": the name must be a string"},
    };
    for (const auto& c : cases) {
      err.clear();
      QVERIFY(!io.loadNames(write(c.file, c.text), err));
      QVERIFY2(err.contains(QLatin1String(c.says)) && err.contains(QLatin1String(c.file)), qPrintable(err));
      QCOMPARE(io.names().inputs, before);
    }
    QVERIFY(!io.loadNames(dir.filePath(QStringLiteral("missing.json")), err));
    QVERIFY(err.contains(QStringLiteral("cannot be read")));
  }
};

WB_WIDGET_TEST_MAIN(TestServoIoPanels)
#include "test_servo_io_panels.moc"
