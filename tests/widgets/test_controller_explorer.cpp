// SPDX-License-Identifier: Apache-2.0
// The controller explorer as a user drives it: run a controller on a worker thread, overlay
// the previous run, the stability hint, the NMPC with a sphere, bad input refused, cancel,
// export. WB_SCREENSHOT_DIR, when set, receives a PNG of the panel after the NMPC run.
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_scale_div.h>

#include "ControllerExplorerPanel.hpp"
#include "WidgetTestMain.hpp"

using wb::widgets::ControllerExplorerPanel;

namespace {
int curves(QwtPlot* p) { return p->itemList(QwtPlotItem::Rtti_PlotCurve).size(); }
bool runAndWait(ControllerExplorerPanel& panel, int timeoutMs = 60000) {
  QSignalSpy done(&panel, &ControllerExplorerPanel::runFinished);
  if (!panel.run()) return false;
  if (!done.wait(timeoutMs)) return false;
  return done.first().first().toBool();
}
}  // namespace

class TestControllerExplorer : public QObject {
  Q_OBJECT
 private slots:
  void runsAndOverlaysThePreviousRun() {
    ControllerExplorerPanel panel;
    panel.resize(1300, 600);
    panel.show();
    panel.setRobot(QStringLiteral("puma560"));
    panel.setController(QStringLiteral("pd"));
    QVERIFY(runAndWait(panel));
    QVERIFY(panel.lastRun().has_value());
    const double pdError = panel.lastRun()->result.maxError;
    QVERIFY(pdError > 0);
    QVERIFY2(panel.message().contains(QStringLiteral("max error")), qPrintable(panel.message()));
    QCOMPARE(curves(panel.plots()[0]), 2);  // q and its reference
    panel.setController(QStringLiteral("computed-torque-pd"));
    QVERIFY(runAndWait(panel));
    QVERIFY(panel.previousRun().has_value());
    QCOMPARE(QString::fromStdString(panel.previousRun()->controller), QStringLiteral("pd"));
    QVERIFY2(panel.lastRun()->result.maxError < 0.1 * pdError, "computed torque tracks far better than PD");
    QCOMPARE(curves(panel.plots()[0]), 3);  // and the previous run, dashed
    QTemporaryDir dir;
    for (const char* ext : {"png", "svg", "pdf"}) {
      const QString f = dir.filePath(QStringLiteral("explorer.") + QLatin1String(ext));
      QVERIFY2(panel.exportPlot(f), ext);
      QVERIFY(QFileInfo(f).size() > 1000);
    }
    QVERIFY(!panel.exportPlot(dir.filePath(QStringLiteral("explorer.bmp"))));
    const QString csv = dir.filePath(QStringLiteral("run.csv"));
    QVERIFY(panel.exportCsv(csv));
    QFile f(csv);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QVERIFY(f.readLine().startsWith("t_s,q1_rad"));
    QVERIFY(f.readAll().count('\n') > 100);
  }

  void hintWarnsOfACoarseSampledLoop() {
    ControllerExplorerPanel panel;
    panel.setController(QStringLiteral("pid"));
    panel.setBandwidth(25);
    QVERIFY2(panel.stabilityHint().contains(QStringLiteral("Routh")), qPrintable(panel.stabilityHint()));
    QVERIFY(panel.stabilityHint().contains(QStringLiteral("well inside")));
    panel.setBandwidth(400);  // wn dt = 0.4 at 1 ms
    QVERIFY2(panel.stabilityHint().contains(QStringLiteral("too coarse")), qPrintable(panel.stabilityHint()));
  }

  void nmpcWithASphereReportsTheClearance() {
    ControllerExplorerPanel panel;
    panel.resize(1300, 640);
    panel.show();
    panel.setRobot(QStringLiteral("stanford"));
    panel.setController(QStringLiteral("nmpc-lm"));
    panel.addSphere(0.0, 0.0, 3.0, 0.1);  // far above: the clearance is plotted, nothing enters it
    QVERIFY(runAndWait(panel));
    const auto& run = *panel.lastRun();
    QVERIFY(!run.clearance.empty());
    QCOMPARE(run.clearance.size(), run.result.t.size());
    QVERIFY(*std::min_element(run.clearance.begin(), run.clearance.end()) > 1.0);
    QVERIFY2(run.result.maxError < 0.01, "the NMPC follows the sweep");
    QVERIFY(panel.message().contains(QStringLiteral("least clearance")));
    QCOMPARE(curves(panel.plots()[3]), 2);  // step time and clearance
    QCOMPARE(curves(panel.plots()[1]), 2);  // error and the NMPC's cost
    QCOMPARE(run.cost.size(), run.result.t.size());
    const QByteArray shots = qgetenv("WB_SCREENSHOT_DIR");
    if (!shots.isEmpty()) panel.grab().save(QString::fromLocal8Bit(shots) + QStringLiteral("/controller-explorer.png"));
  }

  void theFullHorizonMpcIsTheTwelfthAndReportsItsIterations() {
    ControllerExplorerPanel panel;
    panel.resize(1300, 640);
    panel.show();
    panel.setRobot(QStringLiteral("puma560"));  // with motors and friction: the held-target NMPC fails here
    auto* list = panel.findChild<QComboBox*>(QStringLiteral("explorerController"));
    QVERIFY(list);
    QCOMPARE(list->count(), 12);
    QCOMPARE(list->itemText(11), QStringLiteral("nmpc-ddp"));
    panel.setController(QStringLiteral("nmpc-ddp"));
    auto* horizon = panel.findChild<QComboBox*>(QStringLiteral("explorerHorizon"));
    QVERIFY(horizon);
    QCOMPARE(horizon->currentData().toString(), QStringLiteral("100ms"));  // its own 20 steps of 5 ms
    QVERIFY2(panel.stabilityHint().contains(QStringLiteral("DDP")), qPrintable(panel.stabilityHint()));
    QVERIFY(runAndWait(panel));
    const auto& run = *panel.lastRun();
    QCOMPARE(QString::fromStdString(run.controller), QStringLiteral("nmpc-ddp"));
    QVERIFY2(run.result.rmsError < 5e-3, "the MPC follows the sweep on the motor-driven Puma");
    QVERIFY(run.iterationsMax >= 1);
    QVERIFY2(panel.message().contains(QStringLiteral("iterations per cycle")), qPrintable(panel.message()));
    QCOMPARE(run.cost.size(), run.result.t.size());
    const QByteArray shots = qgetenv("WB_SCREENSHOT_DIR");
    if (!shots.isEmpty()) panel.grab().save(QString::fromLocal8Bit(shots) + QStringLiteral("/controller-explorer-ddp.png"));
    panel.setController(QStringLiteral("nmpc-lm"));
    QCOMPARE(horizon->currentData().toString(), QStringLiteral("20ms"));  // back to the held target's own horizon
  }

  void badSphereIsRefusedAndChangesNothing() {
    ControllerExplorerPanel panel;
    panel.setController(QStringLiteral("nmpc-lm"));
    panel.addSphere(0.1, 0.2, 0.3, 0.05);
    auto* table = panel.findChild<QTableWidget*>(QStringLiteral("explorerSpheres"));
    QVERIFY(table);
    table->item(0, 3)->setText(QStringLiteral("-0.2"));
    QString err;
    QVERIFY(panel.spheres(&err).empty());
    QVERIFY2(err.contains(QStringLiteral("sphere 1: radius")), qPrintable(err));
    QVERIFY(!panel.run());
    QVERIFY(panel.message().startsWith(QStringLiteral("Not run: sphere 1")));
    QVERIFY(!panel.lastRun().has_value());
    QVERIFY(!panel.isRunning());
  }

  void aDivergedRunSaysWhenAndKeepsThePreviousReadable() {
    ControllerExplorerPanel panel;
    panel.resize(1300, 600);
    panel.show();
    panel.setRobot(QStringLiteral("puma560"));
    panel.setController(QStringLiteral("pd"));
    QVERIFY(runAndWait(panel));
    const double pdErrorDeg = panel.lastRun()->result.maxError * 180 / M_PI;
    QVERIFY(!panel.lastRun()->result.diverged);
    // wn dt = 10: the sampled loop is far outside its stable range.
    panel.setBandwidth(500);
    panel.setPeriodMs(20);
    QVERIFY(runAndWait(panel));
    const auto& r = panel.lastRun()->result;
    QVERIFY(r.diverged);
    QVERIFY(r.divergedAt > 0 && r.divergedAt < 5);
    const QString m = panel.message();
    QVERIFY2(m.contains(QStringLiteral("diverged at t = ")) && m.contains(QStringLiteral(" s: the loop is unstable")),
             qPrintable(m));
    QVERIFY2(!m.contains(QStringLiteral("final")), qPrintable(m));
    // The scales follow the previous, sound run, not the blow-up.
    auto top = [](QwtPlot* p) { return p->axisScaleDiv(QwtPlot::yLeft).upperBound(); };
    QVERIFY2(top(panel.plots()[1]) < 5 * pdErrorDeg, qPrintable(QString::number(top(panel.plots()[1]))));
    QVERIFY2(std::abs(top(panel.plots()[0])) < 1000, qPrintable(QString::number(top(panel.plots()[0]))));
    QVERIFY2(top(panel.plots()[2]) < 1e4, qPrintable(QString::number(top(panel.plots()[2]))));
    // Alone, it is plotted clipped to what an arm could do.
    ControllerExplorerPanel alone;
    alone.show();
    alone.setController(QStringLiteral("pd"));
    alone.setBandwidth(500);
    alone.setPeriodMs(20);
    QVERIFY(runAndWait(alone));
    for (auto* p : alone.plots())
      QVERIFY2(std::abs(top(p)) <= 1.1e4, qPrintable(p->objectName() + QStringLiteral(": ") + QString::number(top(p))));
  }

  void aTypedValueOutsideTheRangeIsAnnouncedNotClamped() {
    ControllerExplorerPanel panel;
    panel.show();
    auto* box = panel.findChild<QDoubleSpinBox*>(QStringLiteral("explorerBandwidth"));
    QVERIFY(box);
    const QString hint = panel.stabilityHint();
    box->selectAll();
    QTest::keyClicks(box, QStringLiteral("100000"));
    QTest::keyClick(box, Qt::Key_Return);
    QCOMPARE(box->value(), 25.0);
    QVERIFY2(panel.message().contains(
                 QStringLiteral("Bandwidth: 100000 rad/s is outside 0.50 rad/s … 500.00 rad/s; kept 25.00 rad/s")),
             qPrintable(panel.message()));
    QCOMPARE(panel.stabilityHint(), hint);
    auto* period = panel.findChild<QDoubleSpinBox*>(QStringLiteral("explorerPeriod"));
    QVERIFY(period);
    period->selectAll();
    QTest::keyClicks(period, QStringLiteral("50"));
    QTest::keyClick(period, Qt::Key_Return);
    QCOMPARE(period->value(), 1.0);
    QVERIFY2(panel.message().contains(QStringLiteral("Control period: 50 ms")), qPrintable(panel.message()));
  }

  void cancelStopsALongRunAndKeepsTheLastOne() {
    ControllerExplorerPanel panel;
    panel.setRobot(QStringLiteral("stanford"));
    panel.setController(QStringLiteral("nmpc-powell"));  // seconds of work: the cancel lands mid-run
    panel.setHorizon(QStringLiteral("90ms"));
    QSignalSpy done(&panel, &ControllerExplorerPanel::runFinished);
    QVERIFY(panel.run());
    QVERIFY(panel.isRunning());
    QVERIFY(!panel.run());  // one at a time
    panel.cancel();
    QVERIFY(done.wait(60000));
    QCOMPARE(done.first().first().toBool(), false);
    QVERIFY(panel.message().startsWith(QStringLiteral("Cancelled")));
    QVERIFY(!panel.lastRun().has_value());
    QVERIFY(!panel.isRunning());
  }
};

WB_WIDGET_TEST_MAIN(TestControllerExplorer)
#include "test_controller_explorer.moc"
