// SPDX-License-Identifier: Apache-2.0
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <qwt_plot.h>
#include <set>

#include "SplineErrorPanel.hpp"
#include "TrajectoryPanel.hpp"
#include "WidgetTestMain.hpp"
#include "model/RobotLoader.hpp"

using wb::trajectory::Method;
using wb::widgets::SplineErrorPanel;
using wb::widgets::TrajectoryPanel;

class TestTrajectoryPanels : public QObject {
  Q_OBJECT
 private slots:
  void presetsLoadAndEveryMethodIsComputed() {
    TrajectoryPanel p;
    QSignalSpy spy(&p, &TrajectoryPanel::studyChanged);
    p.setRobot(wb::model::loadRobot("rv2f"));
    QVERIFY(spy.count() >= 1);
    QVERIFY(p.presetBox()->count() == 3);  // rv2f-line, -helix, -ellipse
    QVERIFY(p.study());
    QCOMPARE(static_cast<int>(p.study()->entries.size()), 5);
    const int helix = p.presetBox()->findText(QStringLiteral("helix"));
    QVERIFY(helix >= 0);
    p.presetBox()->setCurrentIndex(helix);
    p.applyPreset(helix);
    QCOMPARE(p.pathType()->currentText(), QStringLiteral("helix"));
    QCOMPARE(static_cast<int>(p.study()->knots.t.size()), 6);
    QVERIFY(std::abs(p.field(QStringLiteral("a"))->value() - 0.08) < 1e-12);
  }

  void changingKnotsOrMethodsUpdatesCurvesAndTable() {
    TrajectoryPanel p;
    SplineErrorPanel e;
    connect(&p, &TrajectoryPanel::studyChanged, &e, &SplineErrorPanel::setStudy);
    p.setRobot(wb::model::loadRobot("rv2f"));
    QCOMPARE(e.curveCount(), 5);
    QCOMPARE(e.table()->rowCount(), 5);
    const double before = e.curveMax(Method::Spline3);
    p.knotCount()->setValue(5);
    QCOMPARE(static_cast<int>(p.study()->knots.t.size()), 5);
    QVERIFY2(e.curveMax(Method::Spline3) != before, "fewer knots change the error curve");
    p.methodBox(Method::Ptp5)->setChecked(false);
    QCOMPARE(e.curveCount(), 4);
    QCOMPARE(e.table()->rowCount(), 4);
    QVERIFY(std::isnan(e.curveMax(Method::Ptp5)));
    std::set<QString> shown;
    for (int r = 0; r < e.table()->rowCount(); ++r) shown.insert(e.table()->item(r, 0)->text());
    QVERIFY(!shown.count(QStringLiteral("ptp5")));
    e.quantityBox()->setCurrentIndex(2);  // q' of J1
    QCOMPARE(e.plot()->axisTitle(QwtPlot::yLeft).text(), QStringLiteral("q' [rad/s | m/s]"));
  }

  void aBadParameterKeepsTheLastValidTrajectory() {
    TrajectoryPanel p;
    p.setRobot(wb::model::loadRobot("rv2f"));
    const auto valid = p.study();
    QVERIFY(valid);
    p.field(QStringLiteral("duration"))->setValue(-1.0);
    QVERIFY2(p.message().contains(QStringLiteral("duration must be a positive")), qPrintable(p.message()));
    QVERIFY(p.message().contains(QStringLiteral("last valid")));
    QCOMPARE(p.study(), valid);
    p.field(QStringLiteral("duration"))->setValue(1.0);
    QVERIFY(p.study() != valid);
    p.pathType()->setCurrentText(QStringLiteral("helix"));
    const auto helix = p.study();
    p.field(QStringLiteral("a"))->setValue(0.0);  // zero radius
    QVERIFY2(p.message().contains(QStringLiteral("radii a and b must be positive")), qPrintable(p.message()));
    QCOMPARE(p.study(), helix);
    p.knotCount()->setValue(1);
    QVERIFY(p.message().contains(QStringLiteral("at least 2 knots")));
  }

  void exportsPlotAndData() {
    TrajectoryPanel p;
    SplineErrorPanel e;
    connect(&p, &TrajectoryPanel::studyChanged, &e, &SplineErrorPanel::setStudy);
    p.setRobot(wb::model::loadRobot("rv2f"));
    e.resize(900, 500);
    QTemporaryDir dir;
    for (const char* ext : {"png", "svg", "pdf"}) {
      const QString f = dir.filePath(QStringLiteral("plot.") + QLatin1String(ext));
      QVERIFY(e.exportPlot(f));
      QVERIFY(QFileInfo(f).size() > 1000);
    }
    QVERIFY(!e.exportPlot(dir.filePath(QStringLiteral("plot.bmp"))));
    const QString csv = dir.filePath(QStringLiteral("data.csv"));
    QVERIFY(e.exportCsv(csv));
    QFile f(csv);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QVERIFY(f.readLine().startsWith("t [s],ptp3 error [m]"));
    const QImage img = e.grab().toImage();
    std::set<QRgb> colours;
    for (int y = 0; y < img.height(); y += 3)
      for (int x = 0; x < img.width(); x += 3) colours.insert(img.pixel(x, y));
    QVERIFY(colours.size() > 20);
  }

  void animationMovesTheArm() {
    TrajectoryPanel p;
    p.setRobot(wb::model::loadRobot("rv2f"));
    QSignalSpy spy(&p, &TrajectoryPanel::animatedJoints);
    p.scrubber()->setValue(500);
    QCOMPARE(spy.count(), 1);
    const auto q1 = spy.takeFirst().at(0).value<QVector<double>>();
    QCOMPARE(q1.size(), 6);
    p.setPlaying(true);
    QTRY_VERIFY(spy.count() >= 3);
    p.setPlaying(false);
  }
};

WB_WIDGET_TEST_MAIN(TestTrajectoryPanels)
#include "test_trajectory_panels.moc"
