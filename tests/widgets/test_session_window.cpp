// SPDX-License-Identifier: Apache-2.0
// Sessions through the real window: what is set up in the panels is saved and opens the same
// in another window; the title names the file and marks unsaved changes; a missing file is
// named and the rest opens; a newer format changes nothing; quitting with unsaved changes
// asks; the autosave copy left by a run that did not end is offered back and restores the
// work; a second workbench keeps no copy of its own.
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QLineEdit>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTextStream>
#include <QDoubleSpinBox>
#include <QFile>
#include <QMessageBox>
#include <QPushButton>
#include <QSpinBox>
#include <QSysInfo>
#include <QTemporaryDir>
#include <QTest>

#include "CameraPanel.hpp"
#include "DialogAnswers.hpp"
#include "ControllerExplorerPanel.hpp"
#include "IdentificationPanel.hpp"
#include "JointPanel.hpp"
#include "MainWindow.hpp"
#include "ProgramPanel.hpp"
#include "SessionKeeper.hpp"
#include "TrajectoryPanel.hpp"
#include "VisionBridge.hpp"
#include "WidgetTestMain.hpp"
#include "qt/EngineController.hpp"
#include "session/SessionFile.hpp"

using wb::app::MainWindow;

namespace {
// A window on the RV-2F, no link: the pose is the user's to set.
void openWindow(MainWindow& w) {
  QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
  w.show();
  QVERIFY(QTest::qWaitForWindowExposed(&w));
  w.sessions()->markSaved();
}

// An axis's data for the Identification panel: a first-order response to a PRBS-like input.
QString writeIdentData(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly)) return {};
  QTextStream s(&f);
  s << "t,u,y\n";
  double y = 0;
  unsigned bits = 0xACE1u;
  for (int k = 0; k < 2000; ++k) {
    bits = (bits >> 1) ^ (-(bits & 1u) & 0xB400u);
    const double u = (bits & 1u) ? 0.1 : -0.1;
    y = 0.95 * y + 0.05 * u;
    s << k * 3.5e-3 << ',' << u << ',' << y << '\n';
  }
  return path;
}

// Set something up in every panel a session keeps.
void setUp(MainWindow& w) {
  w.jointPanel()->setJointValues({0.3, 0.4, 1.2, 0.1, 0.8, -0.2});
  w.trajectoryPanel()->knotCount()->setValue(15);
  w.trajectoryPanel()->field(QStringLiteral("duration"))->setValue(6.5);
  w.trajectoryPanel()->methodBox(wb::trajectory::Method::Ptp3)->setChecked(false);
  QString error;
  QVERIFY2(w.programPanel()->openFile(QStringLiteral(WB_RESOURCE_DIR "/programs/rv2f-pick-and-place.wbprog.json"), error),
           qPrintable(error));
  w.explorerPanel()->setController(QStringLiteral("pd"));
  w.explorerPanel()->setBandwidth(42);
  w.explorerPanel()->addSphere(0.4, 0.1, 0.3, 0.07);
  QVERIFY(w.cameraPanel()->placeObstacles({QVector4D(0.2f, -0.1f, 0.05f, 0.03f), QVector4D(0.3f, 0.3f, 0.04f, 0.02f)}));
  w.identificationPanel()->setStructure(QStringLiteral("oe"));
  w.identificationPanel()->setOrders(2, 3, 1, 1, 2, 1);
}

// The rest of what a session keeps: identification data and a fitted model, a camera source,
// the dock layout.
void setUpMore(MainWindow& w, const QString& dataFile, const QString& videoFile) {
  auto* id = w.identificationPanel();
  QVERIFY(id->loadFiles(dataFile, QString(), QStringLiteral("t"), QStringLiteral("u"), QStringLiteral("y")));
  id->setStructure(QStringLiteral("arx"));
  id->setOrders(1, 1, 0, 0, 0, 1);
  QSignalSpy fitted(id, &wb::widgets::IdentificationPanel::fitFinished);
  QVERIFY(id->fit());
  QVERIFY(fitted.wait(30000));
  QVERIFY(fitted.at(0).at(0).toBool());
  QVERIFY(id->validationFit().has_value());
  auto* kind = w.cameraPanel()->findChild<QComboBox*>(QStringLiteral("cameraKind1"));
  auto* where = w.cameraPanel()->findChild<QLineEdit*>(QStringLiteral("cameraLocation1"));
  auto* mode = w.cameraPanel()->findChild<QComboBox*>(QStringLiteral("cameraMode1"));
  QVERIFY(kind && where && mode);
  kind->setCurrentText(QStringLiteral("file"));
  QCOMPARE(kind->currentText(), QStringLiteral("file"));
  where->setText(videoFile);
  mode->setCurrentText(QStringLiteral("160x120@100"));
  w.findChild<QDockWidget*>(QStringLiteral("dock_io"))->hide();
}
}  // namespace

class TestSession : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;  // (WB_TEST_KEEP=1 keeps it to look at)
  QString file(const QString& name) const { return dir_.path() + QLatin1Char('/') + name; }

 private slots:
  void initTestCase() { dir_.setAutoRemove(qgetenv("WB_TEST_KEEP").isEmpty()); }
  void whatIsSetUpIsSavedAndOpensTheSameInAnotherWindow() {
    MainWindow a;
    openWindow(a);
    if (QTest::currentTestFailed()) return;
    setUp(a);
    if (QTest::currentTestFailed()) return;
    const QString video = file(QStringLiteral("cam2.avi"));
    {
      QFile v(video);
      QVERIFY(v.open(QIODevice::WriteOnly));
    }
    setUpMore(a, writeIdentData(file(QStringLiteral("axis.csv"))), video);
    if (QTest::currentTestFailed()) return;
    a.sessions()->refresh();
    QVERIFY(a.sessions()->modified());
    QVERIFY(a.isWindowModified());
    QVERIFY2(a.windowTitle().startsWith(QLatin1String("New session[*]")), qPrintable(a.windowTitle()));
    QString error;
    QVERIFY2(a.sessions()->saveAs(file(QStringLiteral("work")), &error), qPrintable(error));
    QCOMPARE(a.sessions()->path(), file(QStringLiteral("work.wbsession")));  // the suffix is added
    QVERIFY(!a.sessions()->modified());
    QVERIFY(!a.isWindowModified());
    QVERIFY(a.windowTitle().startsWith(QLatin1String("work.wbsession[*] - Tracking Workbench - ")));
    QCOMPARE(a.sessions()->recentFiles().value(0), file(QStringLiteral("work.wbsession")));

    MainWindow b;  // a fresh window on another robot
    QVERIFY(b.loadRobot(QStringLiteral("stanford")));
    b.show();
    QVERIFY(QTest::qWaitForWindowExposed(&b));
    QStringList problems;
    QVERIFY2(b.sessions()->open(file(QStringLiteral("work.wbsession")), true, &problems, &error), qPrintable(error));
    QCOMPARE(QString::fromStdString(b.robot()->name), QStringLiteral("rv2f"));
    QVERIFY2(problems.isEmpty(), qPrintable(problems.join(QLatin1Char('\n'))));
    QVERIFY(!b.sessions()->modified());
    const auto sa = a.captureSession(), sb = b.captureSession();
    QCOMPARE(sb.robot.name, std::string("rv2f"));
    for (std::size_t i = 0; i < sa.joints.size(); ++i) QCOMPARE(sb.joints[i], sa.joints[i]);
    QCOMPARE(b.trajectoryPanel()->knotCount()->value(), 15);
    QCOMPARE(b.trajectoryPanel()->field(QStringLiteral("duration"))->value(), 6.5);
    QVERIFY(!b.trajectoryPanel()->methodBox(wb::trajectory::Method::Ptp3)->isChecked());
    QVERIFY(b.trajectoryPanel()->methodBox(wb::trajectory::Method::Spline3)->isChecked());
    QCOMPARE(b.programPanel()->program().steps.size(), a.programPanel()->program().steps.size());
    QCOMPARE(sb.program, sa.program);
    QCOMPARE(sb.explorer->controller, std::string("pd"));
    QCOMPARE(sb.explorer->bandwidth, 42.0);
    QCOMPARE(sb.explorer->spheres.size(), std::size_t(1));
    QCOMPARE(b.vision()->syntheticObstacles().size(), 2);
    // The identification: its data read again, the model fitted in a, evaluated on it in b.
    QCOMPARE(sb.identification->structure, std::string("arx"));
    QCOMPARE(sb.identification->orders, sa.identification->orders);
    QCOMPARE(QString::fromStdString(sb.identification->dataFile), file(QStringLiteral("axis.csv")));
    QVERIFY(b.identificationPanel()->hasData());
    QVERIFY(b.identificationPanel()->validationFit().has_value());
    QVERIFY(std::abs(*b.identificationPanel()->validationFit() - *a.identificationPanel()->validationFit()) < 1e-9);
    QCOMPARE(b.identificationPanel()->modelTable()->rowCount(), 1);
    QCOMPARE(b.identificationPanel()->modelTable()->item(0, 3)->text(), a.identificationPanel()->modelTable()->item(0, 3)->text());
    // A camera's source and mode, and the docks.
    QCOMPARE(b.vision()->choices().value(1).kind, QStringLiteral("file"));
    QCOMPARE(b.vision()->choices().value(1).location, video);
    QCOMPARE(b.vision()->choices().value(1).mode, QStringLiteral("160x120@100"));
    QVERIFY(b.findChild<QDockWidget*>(QStringLiteral("dock_io"))->isHidden());
    QVERIFY(!b.findChild<QDockWidget*>(QStringLiteral("dock_jog"))->isHidden());
    // The same document, byte for byte, apart from the layout (each window's own size).
    auto noLayout = [](wb::session::Session s) {
      s.layout.clear();
      return wb::session::sessionToJson(s, {});
    };
    QCOMPARE(QString::fromStdString(noLayout(sb)), QString::fromStdString(noLayout(sa)));
    QVERIFY(b.windowTitle().startsWith(QLatin1String("work.wbsession[*]")));

    // A change marks it; saving clears the mark.
    b.trajectoryPanel()->knotCount()->setValue(16);
    b.sessions()->refresh();
    QVERIFY(b.isWindowModified());
    QVERIFY(b.sessions()->save(&error));
    QVERIFY(!b.isWindowModified());
  }

  void aMissingFileIsNamedAndTheRestOpens() {
    MainWindow a;
    openWindow(a);
    if (QTest::currentTestFailed()) return;
    const QString program = file(QStringLiteral("gone.wbprog.json"));
    QVERIFY(QFile::copy(QStringLiteral(WB_RESOURCE_DIR "/programs/rv2f-pick-and-place.wbprog.json"), program));
    QString error;
    QVERIFY(a.programPanel()->openFile(program, error));
    a.trajectoryPanel()->knotCount()->setValue(9);
    QVERIFY(a.sessions()->saveAs(file(QStringLiteral("missing.wbsession")), &error));
    QVERIFY(QFile::remove(program));

    MainWindow b;
    openWindow(b);
    if (QTest::currentTestFailed()) return;
    QStringList problems;
    QVERIFY(b.sessions()->open(file(QStringLiteral("missing.wbsession")), true, &problems, &error));
    QCOMPARE(problems.size(), 1);
    QVERIFY2(problems[0].contains(QStringLiteral("/program: the program '%1' is missing").arg(program)), qPrintable(problems[0]));
    QCOMPARE(b.trajectoryPanel()->knotCount()->value(), 9);  // the rest is there
    QVERIFY(b.programPanel()->fileName().isEmpty());
  }

  void aNewerFormatIsRefusedAndChangesNothing() {
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    w.trajectoryPanel()->knotCount()->setValue(13);
    QFile f(file(QStringLiteral("newer.wbsession")));
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(R"({"format": "wb-session/7", "robot": {"name": "stanford"}})");
    f.close();
    QString error;
    QVERIFY(!w.sessions()->open(f.fileName(), true, nullptr, &error));
    QVERIFY2(error.contains(QStringLiteral("\"wb-session/7\" is a format this workbench does not read")), qPrintable(error));
    QCOMPARE(QString::fromStdString(w.robot()->name), QStringLiteral("rv2f"));
    QCOMPARE(w.trajectoryPanel()->knotCount()->value(), 13);
    QVERIFY(w.sessions()->path().isEmpty());
  }

  void newSessionGoesBackToWhatTheWindowStartsWith() {
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    const std::string fresh = wb::session::sessionToJson([&] {
      auto s = w.captureSession();
      s.layout.clear();
      return s;
    }(), {});
    QVERIFY(w.loadRobot(QStringLiteral("stanford")));
    setUp(w);
    QVERIFY(w.sessions()->newSession());
    auto now = w.captureSession();
    now.layout.clear();
    const std::string after = wb::session::sessionToJson(now, {});
    if (after != fresh) {
      QFile a(file(QStringLiteral("fresh.json"))), b(file(QStringLiteral("after.json")));
      if (a.open(QIODevice::WriteOnly)) a.write(fresh.c_str());
      if (b.open(QIODevice::WriteOnly)) b.write(after.c_str());
    }
    QCOMPARE(QString::fromStdString(after), QString::fromStdString(fresh));
    QVERIFY(!w.sessions()->modified());
  }

  void quittingWithUnsavedChangesAsks() {
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    w.trajectoryPanel()->knotCount()->setValue(21);
    QString text;
    answerNextQuestion(QMessageBox::Cancel, &text);
    QVERIFY(!w.close());
    QVERIFY(w.isVisible());
    QVERIFY2(text.contains(QStringLiteral("has changes that are not saved")), qPrintable(text));
    answerNextQuestion(QMessageBox::Discard);
    QVERIFY(w.close());
  }

  void theCopyOfARunThatDidNotEndIsOfferedAndRestoresTheWork() {
    const QString copy = file(QStringLiteral("autosave.wbsession"));
    {
      MainWindow crashed;
      openWindow(crashed);
      if (QTest::currentTestFailed()) return;
      crashed.sessions()->setAutosavePath(copy);
      QVERIFY(!crashed.sessions()->hasCrashCopy());
      crashed.sessions()->autosaveNow();
      QVERIFY(!QFile::exists(copy));  // nothing unsaved, nothing kept
      crashed.trajectoryPanel()->knotCount()->setValue(19);
      crashed.explorerPanel()->setBandwidth(77);
      crashed.sessions()->autosaveNow();
      QVERIFY(QFile::exists(copy));
      // A second workbench meanwhile: the copy is not its own; it keeps none and offers none.
      MainWindow second;
      openWindow(second);
      if (QTest::currentTestFailed()) return;
      second.sessions()->setAutosavePath(copy);
      QVERIFY(!second.sessions()->hasCrashCopy());
      // The run ends without endCleanly() (as a crash would): the window goes, the copy stays.
      crashed.sessions()->setAutosavePath(file(QStringLiteral("elsewhere.wbsession")));
    }
    QVERIFY(QFile::exists(copy));
    MainWindow next;
    openWindow(next);
    if (QTest::currentTestFailed()) return;
    next.sessions()->setAutosavePath(copy);
    QVERIFY(next.sessions()->hasCrashCopy());
    QVERIFY(next.trajectoryPanel()->knotCount()->value() != 19);
    QVERIFY(next.sessions()->offerRestore(false));
    QCOMPARE(next.trajectoryPanel()->knotCount()->value(), 19);
    QCOMPARE(next.explorerPanel()->setup().bandwidth, 77.0);
    QVERIFY(next.sessions()->modified());  // restored work is unsaved work
    QVERIFY(next.isWindowModified());
    next.sessions()->endCleanly();
    QVERIFY(!QFile::exists(copy));
  }

  void aCopyLeftByARunThatDiedIsFoundThroughItsStaleLock() {
    // What a killed run leaves: the copy, and a lock file naming a process that is gone.
    const QString copy = file(QStringLiteral("died.wbsession"));
    {
      QFile f(copy);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(R"({"format": "wb-session/1", "trajectory": {"path": {"type": "line", "start": [0.3, 0, 0.3], "end": [0.3, 0.1, 0.3], "duration": 2}, "knots": 7}})");
      QFile lock(copy + QStringLiteral(".lock"));
      QVERIFY(lock.open(QIODevice::WriteOnly));
      lock.write(QByteArray::number(0x3fffffff) + "\ntest_session_window\n" + QSysInfo::machineHostName().toUtf8() + "\n");
    }
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    w.sessions()->setAutosavePath(copy);
    QVERIFY(w.sessions()->hasCrashCopy());
    QVERIFY(w.sessions()->offerRestore(false));
    QCOMPARE(w.trajectoryPanel()->knotCount()->value(), 7);
  }

  void connectingOrDisconnectingIsNotAChange() {
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    QVERIFY(w.connectEngine(QStringLiteral("sim")));
    QTRY_VERIFY(w.engine()->lastStatus().cycles > 20);
    w.sessions()->refresh();
    QVERIFY(!w.sessions()->modified());
    w.disconnectEngine();
    w.sessions()->refresh();
    QVERIFY(!w.sessions()->modified());
  }

  void aSessionOpenedInPartShowsAsChangedAndAnotherRobotIsAskedFor() {
    MainWindow a;
    openWindow(a);
    if (QTest::currentTestFailed()) return;
    const QString program = file(QStringLiteral("part.wbprog.json"));
    QVERIFY(QFile::copy(QStringLiteral(WB_RESOURCE_DIR "/programs/rv2f-pick-and-place.wbprog.json"), program));
    QString error;
    QVERIFY(a.programPanel()->openFile(program, error));
    QVERIFY(a.sessions()->saveAs(file(QStringLiteral("part.wbsession")), &error));
    QVERIFY(QFile::remove(program));
    // Opened with a part missing: marked as changed, since saving now would drop that part.
    MainWindow b;
    openWindow(b);
    if (QTest::currentTestFailed()) return;
    QStringList problems;
    QVERIFY(b.sessions()->open(file(QStringLiteral("part.wbsession")), true, &problems, &error));
    QCOMPARE(problems.size(), 1);
    QVERIFY(b.sessions()->modified());
    QVERIFY(b.isWindowModified());
    // Another robot while an arm is connected: asked first; Cancel changes nothing.
    MainWindow c;
    QVERIFY(c.loadRobot(QStringLiteral("stanford")));
    c.show();
    QVERIFY(QTest::qWaitForWindowExposed(&c));
    QVERIFY(c.connectEngine(QStringLiteral("sim")));
    QString question;
    answerNextQuestion(QMessageBox::Cancel, &question);
    QVERIFY(!c.sessions()->open(file(QStringLiteral("part.wbsession")), false, nullptr, &error));
    QVERIFY2(question.contains(QStringLiteral("the simulated arm is reconnected")), qPrintable(question));
    QCOMPARE(QString::fromStdString(c.robot()->name), QStringLiteral("stanford"));
    QVERIFY(c.engine()->connected());
  }

  void aDeclinedCopyIsRemoved() {
    const QString copy = file(QStringLiteral("declined.wbsession"));
    {
      QFile f(copy);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(R"({"format": "wb-session/1", "trajectory": {"path": {"type": "line", "start": [0.3, 0, 0.3], "end": [0.3, 0.1, 0.3], "duration": 2}, "knots": 5}})");
    }
    MainWindow w;
    openWindow(w);
    if (QTest::currentTestFailed()) return;
    w.sessions()->setAutosavePath(copy);
    QVERIFY(w.sessions()->hasCrashCopy());
    clickWhenUp(QStringLiteral("Discard"));
    QVERIFY(!w.sessions()->offerRestore(true));
    QVERIFY(!QFile::exists(copy));
    QVERIFY(w.trajectoryPanel()->knotCount()->value() != 5);
  }
};

WB_WIDGET_TEST_MAIN(TestSession)
#include "test_session_window.moc"
