// SPDX-License-Identifier: Apache-2.0
// The encoder panel: a demo capture and a capture file replayed through the monitor thread
// fill the table (counts, angles, rates, error counters) and the plot; a bad file or a
// missing serial device is named and starts nothing; beside the engine on the simulated
// arm, "Align" makes the encoder angles read the controller's joints.
// WB_SCREENSHOT_DIR, when set, receives a PNG of the window with the panel.
#include <QCheckBox>
#include <QLineEdit>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <fstream>
#include <qwt_plot.h>

#include "EncoderPanel.hpp"
#include "MainWindow.hpp"
#include "WidgetTestMain.hpp"
#include "encoder/Capture.hpp"
#include "model/RobotLoader.hpp"
#include "qt/EngineController.hpp"

using wb::app::MainWindow;
using namespace wb;
using namespace wb::widgets;

class TestEncoderPanel : public QObject {
  Q_OBJECT
 private slots:
  void aReplayedCaptureFillsTheTableWithItsFaultsCounted() {
    EncoderPanel p;
    p.setRobot(model::loadRobot("rv2f"));
    QTemporaryDir dir;
    encoder::GeneratorOptions g;
    g.axes = 6;
    g.duration = 0.1;
    g.corruptRate = 0.02;
    g.silenceRate = 0.02;
    const auto cap = encoder::generateCapture(g);
    const std::string file = dir.filePath(QStringLiteral("bus.txt")).toStdString();
    {
      std::ofstream f(file);
      encoder::writeCapture(f, cap.transfers);
    }
    p.findChild<QCheckBox*>(QStringLiteral("encoderLoop"))->setChecked(false);
    QString err;
    QVERIFY2(p.startSource(QStringLiteral("replay"), QString::fromStdString(file), err), qPrintable(err));
    QTRY_VERIFY_WITH_TIMEOUT((p.poll(), p.snapshot().finished), 5000);
    QCOMPARE(p.table()->rowCount(), 6);
    const auto offline = encoder::replay(cap.transfers, 6);
    for (int i = 0; i < 6; ++i) {
      QCOMPARE(p.table()->item(i, 1)->text(), QString::number(cap.truth[static_cast<std::size_t>(i)].back()));
      QCOMPARE(p.table()->item(i, 7)->text(), QString::number(offline[static_cast<std::size_t>(i)].counters.good));
      QCOMPARE(p.table()->item(i, 11)->text(), QString::number(offline[static_cast<std::size_t>(i)].counters.timedOut));
    }
    QVERIFY(p.statusText().contains(QStringLiteral("replay finished")));
    QVERIFY(p.plot()->itemList(QwtPlotItem::Rtti_PlotCurve).size() == 6);
  }

  void badSourcesAreNamedAndStartNothing() {
    EncoderPanel p;
    p.setRobot(model::loadRobot("rv2f"));
    QString err;
    QVERIFY(!p.startSource(QStringLiteral("replay"), QStringLiteral("/nonexistent/bus.txt"), err));
    QVERIFY2(err.contains(QStringLiteral("/nonexistent/bus.txt")), qPrintable(err));
    QTemporaryDir dir;
    const QString bad = dir.filePath(QStringLiteral("bad.txt"));
    {
      std::ofstream f(bad.toStdString());
      f << "0.0001 1 > 1A\n0.0002 1 < 1A 01 ZZ\n";
    }
    QVERIFY(!p.startSource(QStringLiteral("replay"), bad, err));
    QVERIFY2(err.contains(QStringLiteral("bad.txt")) && err.contains(QStringLiteral("2")), qPrintable(err));
    QVERIFY(!p.startSource(QStringLiteral("serial"), QStringLiteral("/dev/ttyNOSUCH0"), err));
    QVERIFY2(err.contains(QStringLiteral("no such device")), qPrintable(err));
    QVERIFY(!p.startSource(QStringLiteral("serial"), QString(), err));
    QVERIFY(!p.running());
    QVERIFY(p.statusText().startsWith(QStringLiteral("not started")));
  }

  void alignsWithTheControllerBesideTheEngine() {
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.raisePanel(QStringLiteral("encoders"));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.resize(1500, 950);
    QVERIFY(w.connectEngine(QStringLiteral("sim")));
    EncoderPanel* p = w.encoderPanel();
    QString err;
    QVERIFY2(p->startSource(QStringLiteral("demo"), QString(), err), qPrintable(err));
    QTRY_VERIFY_WITH_TIMEOUT(p->snapshot().axes == 6 && p->snapshot().axis[5].valid && p->snapshot().time > 0.5, 5000);
    QTRY_VERIFY(!std::isnan(p->difference(0)));
    p->alignToController();
    for (int i = 0; i < 6; ++i) QVERIFY2(std::abs(p->difference(i)) < 1e-12, qPrintable(QString::number(p->difference(i))));
    QVERIFY(p->table()->item(0, 5)->text() != QStringLiteral("–"));
    QTest::qWait(500);
    const QByteArray shots = qgetenv("WB_SCREENSHOT_DIR");
    if (!shots.isEmpty()) w.grab().save(QString::fromLocal8Bit(shots) + QStringLiteral("/encoders.png"));
    p->stopSource();
    QVERIFY(!p->running());
    w.disconnectEngine();
  }
};

WB_WIDGET_TEST_MAIN(TestEncoderPanel)
#include "test_encoder_panel.moc"
