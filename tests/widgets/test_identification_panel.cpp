// SPDX-License-Identifier: Apache-2.0
// The identification panel as a student drives it: excite an axis of the simulated RV-2F,
// fit each structure on the worker thread, read the comparison table and the plots, scan
// ARX orders, train the neural model and cancel a long training, load a CSV with a bad row
// (named), save a model; and in the window, apply a model to the simulated robot's axis.
// WB_SCREENSHOT_DIR, when set, receives a PNG of the panel.
#include <QComboBox>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <fstream>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>

#include "IdentificationPanel.hpp"
#include "MainWindow.hpp"
#include "WidgetTestMain.hpp"
#include "qt/EngineController.hpp"

using wb::widgets::IdentificationPanel;

namespace {
int curves(QwtPlot* p) { return static_cast<int>(p->itemList(QwtPlotItem::Rtti_PlotCurve).size()); }
bool waitFit(IdentificationPanel& p, int ms = 30000) {
  QSignalSpy spy(&p, &IdentificationPanel::fitFinished);
  if (!p.fit()) return false;
  return spy.wait(ms) && spy.at(0).at(0).toBool();
}
}  // namespace

class TestIdentificationPanel : public QObject {
  Q_OBJECT
 private slots:
  void everyStructureIdentifiesASimulatedAxis() {
    IdentificationPanel p;
    p.resize(1300, 560);
    p.setRobot(QStringLiteral("rv2f"), 6);
    QVERIFY(!p.fit());  // no data yet
    QVERIFY2(p.message()->text().contains(QStringLiteral("No data")), qPrintable(p.message()->text()));
    QVERIFY(p.runExcitation());
    QVERIFY(p.hasData());
    p.setOrders(2, 2, 1, 1, 2, 1);
    for (const char* s : {"arx", "armax", "oe", "bj"}) {
      p.setStructure(QString::fromLatin1(s));
      QVERIFY2(waitFit(p), qPrintable(p.message()->text()));
      QVERIFY2(p.validationFit().value_or(0) > 90.0, qPrintable(p.message()->text()));
    }
    QCOMPARE(p.modelTable()->rowCount(), 4);
    // The summary prints each per cent sign once.
    const QString summary = p.message()->text();
    QVERIFY2(!summary.contains(QStringLiteral("%%")) && summary.contains(QStringLiteral(" %, validation fit ")),
             qPrintable(summary));
    // Every legend entry has a name.
    for (QwtPlot* plot : p.plots())
      for (QwtPlotItem* item : plot->itemList(QwtPlotItem::Rtti_PlotCurve))
        if (item->testItemAttribute(QwtPlotItem::Legend))
          QVERIFY2(!item->title().text().isEmpty(), qPrintable(plot->objectName() + QStringLiteral(": an unnamed legend entry")));
    QCOMPARE(curves(p.plots()[0]), 4);   // measured and model, training and validation
    QVERIFY(curves(p.plots()[1]) >= 3);  // correlations and their bounds
    QVERIFY(p.orderScan());
    QCOMPARE(p.scanTable()->rowCount(), 16);

    p.setStructure(QStringLiteral("nn"));
    p.setEpochs(40);
    QVERIFY2(waitFit(p, 60000), qPrintable(p.message()->text()));
    QCOMPARE(p.modelTable()->rowCount(), 5);
    QCOMPARE(curves(p.plots()[2]), 2);  // loss per epoch, training and validation
    QVERIFY2(p.validationFit().value_or(0) > 80.0, qPrintable(p.message()->text()));

    QTemporaryDir dir;
    p.setStructure(QStringLiteral("oe"));
    QVERIFY(waitFit(p));
    QVERIFY(p.saveModel(dir.path() + QStringLiteral("/oe.json")));
    std::ifstream saved((dir.path() + QStringLiteral("/oe.json")).toStdString());
    std::string text((std::istreambuf_iterator<char>(saved)), std::istreambuf_iterator<char>());
    QVERIFY(text.find("\"type\": \"oe\"") != std::string::npos);
    QVERIFY(!p.saveModel(QStringLiteral("/nonexistent/dir/m.json")));
    QVERIFY(p.message()->text().contains(QStringLiteral("cannot be written")));

    const QByteArray shots = qgetenv("WB_SCREENSHOT_DIR");
    if (!shots.isEmpty()) p.grab().save(QString::fromLocal8Bit(shots) + QStringLiteral("/identification.png"));
  }

  void longTrainingCancelsWithoutFreezing() {
    IdentificationPanel p;
    QVERIFY(p.runExcitation());
    p.setStructure(QStringLiteral("nn"));
    p.setEpochs(5000);
    QSignalSpy spy(&p, &IdentificationPanel::fitFinished);
    QVERIFY(p.fit());
    QVERIFY(p.busy());
    QVERIFY(!p.fit());  // one fit at a time
    QTest::qWait(300);  // the event loop runs meanwhile
    p.cancel();
    QVERIFY(spy.wait(20000));
    QVERIFY(!p.busy());
  }

  void badCsvIsNamedAndChangesNothing() {
    IdentificationPanel p;
    QTemporaryDir dir;
    const QString good = dir.path() + QStringLiteral("/good.csv"), bad = dir.path() + QStringLiteral("/bad.csv");
    {
      std::ofstream g(good.toStdString()), b(bad.toStdString());
      g << "t_s,u,y\n";
      b << "t_s,u,y\n";
      double y = 0, uPrev = 0;
      for (int k = 0; k < 400; ++k) {
        const double u = (k / 20) % 2 ? 1.0 : -1.0;
        y = 0.9 * y + 0.1 * uPrev;  // first order, one sample of delay
        uPrev = u;
        g << 0.01 * k << "," << u << "," << y << "\n";
        if (k == 5) b << "0.05,,0\n";
        else b << 0.01 * k << "," << u << "," << y << "\n";
      }
    }
    QVERIFY(p.loadFiles(good, QString(), QStringLiteral("t_s"), QStringLiteral("u"), QStringLiteral("y")));
    QVERIFY(waitFit(p));
    QVERIFY(p.validationFit().value_or(0) > 99.0);
    QVERIFY(!p.loadFiles(bad, QString(), QStringLiteral("t_s"), QStringLiteral("u"), QStringLiteral("y")));
    QVERIFY2(p.message()->text().contains(QStringLiteral("bad.csv:7: column 'u' has no value")), qPrintable(p.message()->text()));
    QVERIFY2(p.validationFit().value_or(0) > 99.0, "the data and model stay");
    QVERIFY(!p.loadFiles(good, QString(), QStringLiteral("t_s"), QStringLiteral("torque"), QStringLiteral("y")));
    QVERIFY(p.message()->text().contains(QStringLiteral("no column 'torque'")));
  }

  void windowAppliesAModelToTheSimulatedAxis() {
    wb::app::MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.connectEngine(QStringLiteral("sim")));
    auto* p = w.identificationPanel();
    QVERIFY(p->runExcitation());
    p->setStructure(QStringLiteral("oe"));
    QVERIFY(waitFit(*p));
    QTest::mouseClick(p->findChild<QPushButton*>(QStringLiteral("identApply")), Qt::LeftButton);
    QVERIFY2(w.engine()->linkName().contains(QStringLiteral("1 identified axes")), qPrintable(w.engine()->linkName()));
    QVERIFY(w.statusBar()->currentMessage().contains(QStringLiteral("answers as the identified model")));
    // A model of another sample time does not fit the 3.5 ms link: refused, the link stays.
    QString json = QStringLiteral(R"({"type":"oe","A":[1],"B":[0,0.1],"C":[1],"D":[1],"F":[1,-0.9],"nk":1,"dt":0.00711})");
    QVERIFY(!w.applyIdentifiedAxis(2, json));
    QVERIFY(w.engine()->connected());
    QVERIFY(w.engine()->linkName().contains(QStringLiteral("1 identified axes")));
  }
};

WB_WIDGET_TEST_MAIN(TestIdentificationPanel)
#include "test_identification_panel.moc"
