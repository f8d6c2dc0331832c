// SPDX-License-Identifier: Apache-2.0
// The Replay dock through the real window: a recording the recorder wrote opens with its
// summary; its plots are drawn at no more than two points per pixel column; the cursor shows
// the recorded arm in the 3D view (the ghost its command) until Live view or motion; a span
// dragged on one plot is the span of all; a step is one cycle; a second recording is laid
// over it with a table of both's tracking errors; the span exports as a recording; a
// malformed row is named and the rest loads; a file that is not a recording changes nothing.
#include <QApplication>
#include <QFile>
#include <QLabel>
#include <QProcess>
#include <QPushButton>
#include <QSlider>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTextStream>
#include <cmath>
#include <qwt_plot.h>
#include <qwt_plot_canvas.h>
#include <qwt_scale_div.h>

#include "ArmView.hpp"
#include "MainWindow.hpp"
#include "ReplayPanel.hpp"
#include "Units.hpp"
#include "WidgetTestMain.hpp"
#include "engine/MoveTo.hpp"
#include "model/RobotLoader.hpp"
#include "qt/EngineController.hpp"
#include "record/CsvRecorder.hpp"
#include "record/RecordingSummary.hpp"

using wb::app::MainWindow;

namespace {
constexpr double kPeriod = 3.5e-3;

// `rows` cycles of the RV-2F with a tracking error that grows with `gain`, a stop at the end.
void writeRecording(const QString& path, int rows, double gain) {
  const auto m = std::make_shared<const wb::model::RobotModel>(wb::model::loadRobot("rv2f"));
  wb::record::CsvRecorder rec;
  std::string err;
  QVERIFY2(rec.open(path.toStdString(), {"rv2f", "sim", "test", kPeriod, 6, m}, err), err.c_str());
  for (int c = 0; c < rows; ++c) {
    wb::engine::CycleSample s;
    s.cycle = static_cast<std::uint64_t>(c);
    s.t = c * kPeriod;
    s.dof = 6;
    for (int i = 0; i < 6; ++i) {
      const auto k = static_cast<std::size_t>(i);
      s.qRef[k] = (i == 2 ? 1.4 : 0.2) + 0.3 * std::sin(0.8 * s.t + i);
      s.q[k] = s.qRef[k] - gain * (i + 1) * std::sin(3.0 * s.t);
      s.qCmd[k] = s.qRef[k];
    }
    s.wakeLatencyNs = 60000 + (c % 97) * 100;
    s.computeNs = 20000;
    s.stop = c == rows - 1 ? wb::engine::StopReason::EStop : wb::engine::StopReason::None;
    rec.write(s);
  }
  rec.close("the test ended it");
}

void openWindow(MainWindow& w) {
  QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
  w.show();
  QVERIFY(QTest::qWaitForWindowExposed(&w));
  w.raisePanel(QStringLiteral("replay"));
}

bool openAndWait(wb::widgets::ReplayPanel* p, const QString& file, bool compare = false, QString* error = nullptr) {
  QSignalSpy spy(p, &wb::widgets::ReplayPanel::opened);
  if (!p->openFile(file, compare)) return false;
  if (!spy.wait(20000)) return false;
  if (error) *error = spy.at(0).at(1).toString();
  return spy.at(0).at(0).toBool();
}
}  // namespace

class TestReplay : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString file(const QString& n) const { return dir_.path() + QLatin1Char('/') + n; }

 private slots:
  void initTestCase() {
    writeRecording(file(QStringLiteral("a.csv")), 20000, 2e-3);
    writeRecording(file(QStringLiteral("b.csv")), 12000, 1e-3);
  }

  void aRecordingOpensWithItsSummaryAndPlotsDrawnPerPixelColumn() {
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    auto* p = w.replayPanel();
    QString error;
    QVERIFY2(openAndWait(p, file(QStringLiteral("a.csv")), false, &error), qPrintable(error));
    QCOMPARE(p->recording()->rows(), std::size_t(20000));
    QVERIFY(!w.replaying());  // opening does not take the 3D view; moving the cursor does
    QVERIFY2(p->summaryText().contains(QStringLiteral("20000 cycles, 0 dropped, stopped: ")), qPrintable(p->summaryText()));
    // The tracking error per joint: max 2 mrad times the joint's number, RMS that over √2.
    QTableWidget* t = p->comparisonTable();
    QCOMPARE(t->rowCount(), 6);
    QVERIFY(t->isColumnHidden(3));  // no second recording
    for (int j = 0; j < 6; ++j) {
      QCOMPARE(t->item(j, 1)->text(), wb::widgets::fixed(2.0 * (j + 1), 3));
      QVERIFY(std::abs(t->item(j, 2)->text().toDouble() - 2.0 * (j + 1) / std::sqrt(2.0)) < 2e-3 * (j + 1));
    }
    // Joint 1 and its reference, its error, x y z and two timing curves: each at most two
    // points per pixel column, far fewer than the 20 000 rows.
    for (int k = 0; k < 4; ++k) {
      const int width = p->plots()[k]->canvas()->width();  // named in the message
      const int curves = std::array<int, 4>{2, 1, 3, 2}[static_cast<std::size_t>(k)];
      // (A resize redraws within 60 ms: the layout may still settle.)
      QTRY_VERIFY2(p->pointsDrawn(k) > 0 && p->pointsDrawn(k) <= curves * 2 * std::max(100, p->plots()[k]->canvas()->width()),
               qPrintable(QStringLiteral("plot %1: %2 points, canvas %3 px").arg(k).arg(p->pointsDrawn(k)).arg(width)));
    }
    const auto div = p->plots()[0]->axisScaleDiv(QwtPlot::xBottom);
    QCOMPARE(div.lowerBound(), 0.0);
    QCOMPARE(div.upperBound(), 19999 * kPeriod);
  }

  void theCursorShowsTheRecordedArmUntilLiveViewOrMotion() {
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    QVERIFY(w.connectEngine(QStringLiteral("sim")));
    auto* p = w.replayPanel();
    QVERIFY(openAndWait(p, file(QStringLiteral("a.csv"))));
    // The simulated arm settles after connecting: the cursor takes the view once it is still.
    QTRY_VERIFY_WITH_TIMEOUT((p->setTime(p->recording()->column("t_s")->at(8000)), w.replaying()), 5000);
    QVERIFY2(w.armView()->replayBanner().contains(QStringLiteral("REPLAY a.csv — t = 28.000 s")),
             qPrintable(w.armView()->replayBanner()));
    QVERIFY(w.armView()->ghostShown());
    // A step is one cycle.
    const double before = p->time();
    p->stepCycles(1);
    QVERIFY(std::abs(p->time() - before - kPeriod) < 1e-9);
    p->stepCycles(-3);
    QVERIFY(std::abs(p->time() - before + 2 * kPeriod) < 1e-9);
    // Live view: the arm as it is again.
    QTest::mouseClick(p->findChild<QPushButton*>(QStringLiteral("replayLive")), Qt::LeftButton);
    QVERIFY(!w.replaying());
    QVERIFY(w.armView()->replayBanner().isEmpty());
    QVERIFY(!w.armView()->ghostShown());
    // Back in replay, then the arm moves: the 3D view shows the arm at once.
    QTRY_VERIFY_WITH_TIMEOUT((p->setTime(10.0), w.replaying()), 5000);
    Eigen::VectorXd target = w.robot()->readyPose();
    target[0] += 1.0;  // slowly: it still moves when the cursor is tried again below
    w.engine()->post(wb::engine::EngineCommand::run(std::make_shared<wb::engine::MoveTo>(*w.robot(), target, 0.1)));
    QTRY_VERIFY_WITH_TIMEOUT(!w.replaying(), 5000);
    QVERIFY(w.armView()->replayBanner().isEmpty());
    p->setTime(20.0);  // and while it moves the cursor does not take the view
    QVERIFY(!w.replaying());
    w.engine()->eStop();
  }

  void aRunRecordedByTheCliReplaysAtTheRecordedJoints() {
    const QString rec = file(QStringLiteral("run.csv"));
    QProcess cli;
    cli.start(QStringLiteral(WB_CLI), {QStringLiteral("run"), QStringLiteral("--preset"), QStringLiteral("helix"),
                                       QStringLiteral("--virtual-time"), QStringLiteral("--record"), rec});
    QVERIFY(cli.waitForFinished(120000));
    QVERIFY2(cli.exitCode() == 0, cli.readAllStandardError().constData());
    // The file read here on its own: the header's names, then one row of numbers per line.
    QFile f(rec);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QStringList lines = QString::fromUtf8(f.readAll()).split(QLatin1Char('\n'), Qt::SkipEmptyParts);
    const QStringList header = lines[0].split(QLatin1Char(','));
    auto col = [&](const QString& n) { return header.indexOf(n); };
    std::vector<std::vector<double>> rows;
    for (int i = 1; i < lines.size(); ++i) {
      std::vector<double> r;
      for (const QString& v : lines[i].split(QLatin1Char(','))) r.push_back(v.toDouble());
      rows.push_back(r);
    }
    QVERIFY(rows.size() > 100);
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    auto* p = w.replayPanel();
    QVERIFY(openAndWait(p, rec));
    QCOMPARE(p->recording()->rows(), rows.size());
    auto* scrub = p->findChild<QSlider*>(QStringLiteral("replayScrubber"));
    for (double share : {0.1, 0.37, 0.5, 0.81, 1.0}) {
      scrub->setValue(static_cast<int>(share * scrub->maximum()));
      const double t = p->time();
      std::size_t row = 0;  // the last row at or before t
      while (row + 1 < rows.size() && rows[row + 1][static_cast<std::size_t>(col(QStringLiteral("t_s")))] <= t + 1e-12) ++row;
      const QVector<double> shown = w.armView()->jointValues(), ghost = w.armView()->ghostJointValues();
      QCOMPARE(shown.size(), 6);
      for (int j = 0; j < 6; ++j) {
        QCOMPARE(shown[j], rows[row][static_cast<std::size_t>(col(QStringLiteral("q%1_rad").arg(j + 1)))]);
        QCOMPARE(ghost[j], rows[row][static_cast<std::size_t>(col(QStringLiteral("q_cmd%1_rad").arg(j + 1)))]);
      }
      for (int k = 0; k < 4; ++k) QCOMPARE(p->cursorOn(k), t);
    }
    // The table's max and RMS tracking error, computed here from the file's columns.
    QTableWidget* table = p->comparisonTable();
    for (int j = 0; j < 6; ++j) {
      double maxE = 0, sum = 0;
      for (const auto& r : rows) {
        const double e = r[static_cast<std::size_t>(col(QStringLiteral("q_ref%1_rad").arg(j + 1)))] -
                         r[static_cast<std::size_t>(col(QStringLiteral("q%1_rad").arg(j + 1)))];
        maxE = std::max(maxE, std::abs(e));
        sum += e * e;
      }
      QVERIFY(std::abs(table->item(j, 1)->text().toDouble() - maxE * 1e3) <= 5e-4);
      QVERIFY(std::abs(table->item(j, 2)->text().toDouble() - std::sqrt(sum / rows.size()) * 1e3) <= 5e-4);
    }
  }

  void aSpanDraggedOnOnePlotIsTheSpanOfAll() {
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    auto* p = w.replayPanel();
    QVERIFY(openAndWait(p, file(QStringLiteral("a.csv"))));
    // Drag across the middle third of the error plot's canvas.
    QWidget* canvas = p->plots()[1]->canvas();
    const int y = canvas->height() / 2, x0 = canvas->width() / 3, x1 = 2 * canvas->width() / 3;
    QTest::mousePress(canvas, Qt::LeftButton, Qt::NoModifier, QPoint(x0, y));
    for (int x = x0; x <= x1; x += 10) {
      QMouseEvent move(QEvent::MouseMove, QPoint(x, y), Qt::LeftButton, Qt::LeftButton, Qt::NoModifier);
      QApplication::sendEvent(canvas, &move);
    }
    QTest::mouseRelease(canvas, Qt::LeftButton, Qt::NoModifier, QPoint(x1, y));
    const double whole = 19999 * kPeriod;
    QVERIFY2(p->spanStart() > 0.25 * whole && p->spanStart() < 0.42 * whole, qPrintable(QString::number(p->spanStart())));
    QVERIFY2(p->spanEnd() > 0.58 * whole && p->spanEnd() < 0.75 * whole, qPrintable(QString::number(p->spanEnd())));
    for (QwtPlot* plot : p->plots()) {
      QCOMPARE(plot->axisScaleDiv(QwtPlot::xBottom).lowerBound(), p->spanStart());
      QCOMPARE(plot->axisScaleDiv(QwtPlot::xBottom).upperBound(), p->spanEnd());
    }
    // The span exports as a recording of its own.
    QString error;
    QVERIFY2(p->exportSpan(file(QStringLiteral("span.csv")), error), qPrintable(error));
    const auto cut = wb::record::loadRecording(file(QStringLiteral("span.csv")).toStdString());
    const auto& t = *p->recording()->column("t_s");
    const auto inSpan = std::count_if(t.begin(), t.end(), [&](double v) { return v >= p->spanStart() && v <= p->spanEnd(); });
    QCOMPARE(static_cast<long>(cut.rows()), static_cast<long>(inSpan));
    QVERIFY(cut.info.hasSidecar);
    QVERIFY(p->exportPlots(file(QStringLiteral("replay.svg"))));
    QVERIFY(QFile(file(QStringLiteral("replay.svg"))).size() > 1000);
    p->setSpan(p->startTime(), p->endTime());
    QCOMPARE(p->plots()[2]->axisScaleDiv(QwtPlot::xBottom).upperBound(), whole);
  }

  void aSecondRecordingIsLaidOverWithBothTrackingErrors() {
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    auto* p = w.replayPanel();
    QVERIFY(!p->openFile(file(QStringLiteral("b.csv")), true));  // nothing to compare with yet
    QVERIFY(openAndWait(p, file(QStringLiteral("a.csv"))));
    QVERIFY(openAndWait(p, file(QStringLiteral("b.csv")), true));
    QTableWidget* t = p->comparisonTable();
    QVERIFY(t->isVisible());
    QCOMPARE(t->rowCount(), 6);
    const auto sb = wb::record::summarize(*p->comparison());
    for (int j = 0; j < 6; ++j) {
      QCOMPARE(t->item(j, 1)->text().toDouble(), std::round(2e-3 * (j + 1) * 1e6) / 1e3);  // max, first: 2 mrad per joint index
      QCOMPARE(t->item(j, 3)->text().toDouble(), std::round(sb.maxTrackingError[static_cast<std::size_t>(j)] * 1e6) / 1e3);
    }
    // Aligned at the first stop: each ends on its stop, so the second is shifted by the difference.
    p->setAlignment(true, 0.0);
    QCOMPARE(p->comparisonShift(), (19999 - 11999) * kPeriod);
    p->setAlignment(false, 1.5);
    QCOMPARE(p->comparisonShift(), 1.5);
    p->setJoint(0);  // all joints: the first's and the second's
    QTRY_VERIFY(p->pointsDrawn(1) > 0);
    QVERIFY(!t->isColumnHidden(3));
    p->closeComparison();
    QVERIFY(t->isColumnHidden(3));
    QVERIFY(!p->comparison());
  }

  void aControllerExplorerRunComparesAsASecondRecording() {
    // The explorer's Export CSV: t_s, q, q_ref, tau, step_us, and no sidecar.
    QFile f(file(QStringLiteral("explorer.csv")));
    QVERIFY(f.open(QIODevice::WriteOnly));
    QTextStream s(&f);
    s.setRealNumberPrecision(12);
    s << "t_s";
    for (const char* g : {"q", "q_ref", "tau"})
      for (int j = 1; j <= 6; ++j) s << ',' << g << j << (g[0] == 't' ? "_nm" : "_rad");
    s << ",step_us\n";
    for (int k = 0; k < 3000; ++k) {
      const double t = k * 1e-3;
      s << t;
      for (int j = 0; j < 6; ++j) s << ',' << 0.5 - 1e-3 * (j + 1) * std::sin(5 * t);
      for (int j = 0; j < 6; ++j) s << ',' << 0.5;
      for (int j = 0; j < 6; ++j) s << ',' << 1.0;
      s << ",12\n";
    }
    s.flush();
    f.close();
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    auto* p = w.replayPanel();
    QVERIFY(openAndWait(p, file(QStringLiteral("a.csv"))));
    QString error;
    QVERIFY2(openAndWait(p, f.fileName(), true, &error), qPrintable(error));
    QTableWidget* t = p->comparisonTable();
    for (int j = 0; j < 6; ++j) QVERIFY(std::abs(t->item(j, 3)->text().toDouble() - (j + 1)) < 2e-3);  // 1 mrad per joint index
    QVERIFY2(p->summaryText().contains(QStringLiteral("2nd: <b>explorer.csv</b>")), qPrintable(p->summaryText()));
  }

  void aMalformedRowIsNamedAndTheRestLoads() {
    QFile in(file(QStringLiteral("b.csv")));
    QVERIFY(in.open(QIODevice::ReadOnly));
    QStringList lines = QString::fromUtf8(in.readAll()).split(QLatin1Char('\n'));
    lines[6] = lines[6].replace(QLatin1Char(','), QStringLiteral(",x"), Qt::CaseSensitive).left(40);
    QFile out(file(QStringLiteral("bad.csv")));
    QVERIFY(out.open(QIODevice::WriteOnly));
    out.write(lines.join(QLatin1Char('\n')).toUtf8());
    out.close();
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    auto* p = w.replayPanel();
    QVERIFY(openAndWait(p, file(QStringLiteral("bad.csv"))));
    QVERIFY2(p->message().contains(QStringLiteral("1 malformed row(s) left out, the first: %1: line 7").arg(file(QStringLiteral("bad.csv")))),
             qPrintable(p->message()));
    QCOMPARE(p->recording()->rows(), std::size_t(11999));
  }

  void aFileThatIsNotARecordingChangesNothing() {
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    auto* p = w.replayPanel();
    QVERIFY(openAndWait(p, file(QStringLiteral("a.csv"))));
    QFile f(file(QStringLiteral("notes.csv")));
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("a,b\n1,2\n");
    f.close();
    QString error;
    QVERIFY(!openAndWait(p, f.fileName(), false, &error));
    QVERIFY2(error.contains(f.fileName() + QStringLiteral(": no t_s column")), qPrintable(error));
    QVERIFY2(p->message().startsWith(QStringLiteral("Not opened: ")), qPrintable(p->message()));
    QCOMPARE(p->recording()->rows(), std::size_t(20000));  // the open one stays
    // Two runs appended to one file: time runs backwards, and the replay could not find its rows.
    QFile twice(file(QStringLiteral("twice.csv")));
    QVERIFY(twice.open(QIODevice::WriteOnly));
    twice.write("t_s,q1_rad\n0,0\n1,0\n0.5,0\n");
    twice.close();
    QVERIFY(!openAndWait(p, twice.fileName(), false, &error));
    QVERIFY2(error.contains(twice.fileName() + QStringLiteral(": t_s: runs backwards at data row 3")), qPrintable(error));
    QCOMPARE(p->recording()->rows(), std::size_t(20000));
  }

  void aRecordingOfAnotherArmIsNotDrawnOnThisOne() {
    // Three joints' columns only: a recording of another arm.
    QFile f(file(QStringLiteral("three.csv")));
    QVERIFY(f.open(QIODevice::WriteOnly));
    QTextStream s(&f);
    s << "t_s,q1_rad,q2_rad,q3_rad\n";
    for (int i = 0; i < 100; ++i) s << i * kPeriod << ",0.1,0.2,0.3\n";
    s.flush();
    f.close();
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    auto* p = w.replayPanel();
    QVERIFY(openAndWait(p, f.fileName()));
    p->setTime(0.1);
    QVERIFY(!w.replaying());
    QVERIFY2(w.statusBar()->currentMessage().contains(QStringLiteral("The recording has 3 joints")),
             qPrintable(w.statusBar()->currentMessage()));
  }

  // With WB_SCREENSHOT_DIR set: the Replay dock at the default window size, for README.
  void screenshot() {
    const QByteArray dir = qgetenv("WB_SCREENSHOT_DIR");
    if (dir.isEmpty()) QSKIP("WB_SCREENSHOT_DIR not set");
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    auto* p = w.replayPanel();
    QVERIFY(openAndWait(p, QString::fromLocal8Bit(qgetenv("WB_REPLAY_A"))));
    if (!qgetenv("WB_REPLAY_B").isEmpty()) QVERIFY(openAndWait(p, QString::fromLocal8Bit(qgetenv("WB_REPLAY_B")), true));
    p->setTime(p->startTime() + 0.55 * (p->endTime() - p->startTime()));
    QTest::qWait(2500);
    QVERIFY(w.armView()->grabWithView(&w).save(QString::fromLocal8Bit(dir) + QStringLiteral("/replay.png")));
  }
};

WB_WIDGET_TEST_MAIN(TestReplay)
#include "test_replay.moc"
