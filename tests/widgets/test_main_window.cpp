// SPDX-License-Identifier: Apache-2.0
#include <QAction>
#include <QComboBox>
#include <QDockWidget>
#include <QFileInfo>
#include <QGuiApplication>
#include <QLabel>
#include <QLineEdit>
#include <QScrollArea>
#include <QScrollBar>
#include <QTabBar>
#include <QTabWidget>
#include <QMenu>
#include <QPushButton>
#include <QScreen>
#include <QFile>
#include <QMessageBox>
#include <QSettings>
#include <QSignalSpy>
#include <QSlider>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <set>

#include "ArmView.hpp"
#include "CameraPanel.hpp"
#include "JointPanel.hpp"
#include "JogPanel.hpp"
#include "MainWindow.hpp"
#include <QVTKOpenGLStereoWidget.h>
#include "PoseText.hpp"
#include "WidgetTestMain.hpp"
#include "kinematics/ForwardKinematics.hpp"

using wb::app::MainWindow;

namespace {

int distinctColours(const QImage& img) {
  std::set<QRgb> colours;
  for (int y = 0; y < img.height(); y += 2)
    for (int x = 0; x < img.width(); x += 2) colours.insert(img.pixel(x, y));
  return static_cast<int>(colours.size());
}

// Pixels whose colour is close to the arm's orange links.
int orangePixels(const QImage& img) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = img.pixelColor(x, y);
      if (c.red() > 150 && c.green() > 60 && c.green() < 170 && c.blue() < 90 && c.red() - c.blue() > 100) ++n;
    }
  return n;
}

// Pixels close to a pure green (the URDF test arm's colour).
int greenPixels(const QImage& img) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = img.pixelColor(x, y);
      if (c.green() > 90 && c.green() > 2 * c.red() && c.green() > 2 * c.blue()) ++n;
    }
  return n;
}

/// A two-joint URDF arm with an STL base, a green box and a green cylinder.
QString writeUrdfArm(const QTemporaryDir& dir) {
  QFile stl(dir.filePath(QStringLiteral("base.stl")));
  stl.open(QIODevice::WriteOnly);
  // A square pyramid, 0.3 m wide and 0.15 m high.
  stl.write(
      "solid p\n"
      "facet normal 0 0 -1\nouter loop\nvertex -0.15 -0.15 0\nvertex 0.15 0.15 0\nvertex 0.15 -0.15 0\nendloop\nendfacet\n"
      "facet normal 0 0 -1\nouter loop\nvertex -0.15 -0.15 0\nvertex -0.15 0.15 0\nvertex 0.15 0.15 0\nendloop\nendfacet\n"
      "facet normal 0 -1 1\nouter loop\nvertex -0.15 -0.15 0\nvertex 0.15 -0.15 0\nvertex 0 0 0.15\nendloop\nendfacet\n"
      "facet normal 1 0 1\nouter loop\nvertex 0.15 -0.15 0\nvertex 0.15 0.15 0\nvertex 0 0 0.15\nendloop\nendfacet\n"
      "facet normal 0 1 1\nouter loop\nvertex 0.15 0.15 0\nvertex -0.15 0.15 0\nvertex 0 0 0.15\nendloop\nendfacet\n"
      "facet normal -1 0 1\nouter loop\nvertex -0.15 0.15 0\nvertex -0.15 -0.15 0\nvertex 0 0 0.15\nendloop\nendfacet\n"
      "endsolid p\n");
  stl.close();
  QFile f(dir.filePath(QStringLiteral("arm.urdf")));
  f.open(QIODevice::WriteOnly);
  f.write(R"(<robot name="greenarm">
  <material name="green"><color rgba="0.1 0.8 0.1 1"/></material>
  <link name="base"><visual><geometry><mesh filename="base.stl"/></geometry><material name="green"/></visual></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.15"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.04" length="0.4"/></geometry><material name="green"/></visual></link>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.4"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <link name="l2"><inertial><origin xyz="0.15 0 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.06 0.06"/></geometry><material name="green"/></visual></link>
  <joint name="tool" type="fixed"><parent link="l2"/><child link="tcp"/><origin xyz="0.3 0 0"/></joint>
  <link name="tcp"/>
</robot>
)");
  f.close();
  return dir.filePath(QStringLiteral("arm.urdf"));
}

}  // namespace

class TestMainWindow : public QObject {
  Q_OBJECT
 private slots:
  void movingASliderChangesTheToolPoseShown() {
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const QString before = w.poseText();
    QVERIFY(before.contains(QStringLiteral("z 965.0 mm")));  // home = zero pose, tool at 965 mm
    w.jointPanel()->slider(1)->setValue(300);                // J2 to 30 deg
    QTRY_VERIFY(w.poseText() != before);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
    q[1] = 30.0 * M_PI / 180;
    QCOMPARE(w.poseText(), wb::widgets::poseText(wb::kinematics::toolPose(*w.robot(), q)));
  }

  void theArmViewRendersAndFollowsTheJoints() {
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.resize(1200, 800);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    const QImage a = w.armView()->grabView();
    QVERIFY(a.width() > 200 && a.height() > 200);
    QVERIFY2(distinctColours(a) > 20, "the 3D view is not one flat colour");
    QVERIFY2(orangePixels(a) > 200, "the arm's links are visible");
    QVERIFY2(w.armView()->overlayCurveCount() >= 6, "the reference path and every method's path are drawn");
    w.jointPanel()->slider(1)->setValue(600);  // J2 to 60 deg: the arm leans over
    QTRY_VERIFY(w.poseText().contains(QStringLiteral("pitch")));
    QTest::qWait(100);
    const QImage b = w.armView()->grabView();
    int changed = 0;
    for (int y = 0; y < a.height(); y += 2)
      for (int x = 0; x < a.width(); x += 2) changed += a.pixel(x, y) != b.pixel(x, y);
    QVERIFY2(changed > 500, "the picture changes when a joint moves");
  }

  void aUrdfArmIsDrawnWithItsMeshesAndShapes() {
    QTemporaryDir dir;
    MainWindow w;
    QVERIFY(w.loadRobot(writeUrdfArm(dir)));
    QCOMPARE(w.robot()->dof(), 2);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.resize(1200, 800);  // after show: before it, tabbed docks count side by side
    QTest::qWait(50);
    QCOMPARE(w.armView()->visualCount(), 3);
    QVERIFY(!w.armView()->stickFigureShown());
    const QImage a = w.armView()->grabView();
    QVERIFY2(greenPixels(a) > 1000, qPrintable(QString::number(greenPixels(a))));
    QVERIFY2(orangePixels(a) < 50, "no stick figure under the meshes");
    w.jointPanel()->slider(1)->setValue(900);  // j2 to 90 degrees: the box points down
    QTest::qWait(100);
    const QImage b = w.armView()->grabView();
    int changed = 0;
    for (int y = 0; y < a.height(); y += 2)
      for (int x = 0; x < a.width(); x += 2) changed += a.pixel(x, y) != b.pixel(x, y);
    QVERIFY2(changed > 300, "the meshes follow the joints");
    const QByteArray shots = qgetenv("WB_SCREENSHOT_DIR");
    if (!shots.isEmpty()) w.armView()->grabWithView(&w).save(QString::fromLocal8Bit(shots) + QStringLiteral("/urdf-arm.png"));
    // Back to a robot without visuals: the stick figure again.
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    QCOMPARE(w.armView()->visualCount(), 0);
    QVERIFY(w.armView()->stickFigureShown());
  }

  void aBadRobotFileShowsAnErrorAndKeepsTheRobot() {
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.show();
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("broken.json"));
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(R"({"name": "broken", "convention": "dh", "joints": [{"a": 1, "limits": {"position": [1, -1]}}]})");
    f.close();

    QString dialogText;
    QTimer::singleShot(200, [&] {
      auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
      if (!box) return;
      dialogText = box->text();
      box->accept();
    });
    QVERIFY(!w.loadRobot(path));
    QVERIFY2(dialogText.contains(QStringLiteral("/joints/0/limits/position")), qPrintable(dialogText));
    QVERIFY(dialogText.contains(QStringLiteral("min > max")));
    QVERIFY(dialogText.contains(path));
    QCOMPARE(QString::fromStdString(w.robot()->name), QStringLiteral("rv2f"));
    QCOMPARE(w.jointPanel()->jointValues().size(), 6);
  }

  void theRobotSelectorSwitchesRobotsAndIsRemembered() {
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto* combo = w.findChild<QComboBox*>(QStringLiteral("robotSelector"));
    QVERIFY(combo);
    const int twolink = combo->findData(QStringLiteral("twolink"));
    QVERIFY(twolink >= 0);
    combo->setCurrentIndex(twolink);
    emit combo->activated(twolink);
    QCOMPARE(QString::fromStdString(w.robot()->name), QStringLiteral("twolink"));
    QCOMPARE(w.jointPanel()->jointValues().size(), 2);
    QTRY_VERIFY(w.poseText().contains(QStringLiteral("x 2000.0")));
    QCOMPARE(QSettings().value(QStringLiteral("robot/last")).toString(), QStringLiteral("twolink"));
  }

  void theFirstWindowFitsTheScreenAndASavedOneIsKept() {
    for (const QRect screen : {QRect(0, 0, 1920, 1080 - 40), QRect(0, 0, 1366, 768 - 32)}) {
      const QRect r = MainWindow::initialGeometry(screen, QRect());
      QVERIFY(screen.contains(r));
      QCOMPARE(r.width(), screen.width() * 9 / 10);
      QCOMPARE(r.height(), screen.height() * 9 / 10);
      QVERIFY(std::abs(r.center().x() - screen.center().x()) <= 1 && std::abs(r.center().y() - screen.center().y()) <= 1);
      // A saved window that fits is kept; one hanging over an edge is moved in; one larger
      // than this screen (saved on a bigger one, or the 5490 px of old) is fitted again.
      QCOMPARE(MainWindow::initialGeometry(screen, QRect(100, 80, 1000, 640)), QRect(100, 80, 1000, 640));
      const QRect moved = MainWindow::initialGeometry(screen, QRect(screen.width() - 300, 50, 1000, 640));
      QVERIFY(screen.contains(moved));
      QCOMPARE(moved.size(), QSize(1000, 640));
      QCOMPARE(MainWindow::initialGeometry(screen, QRect(0, 0, 5490, 965)), r);
    }
  }

  void theWindowOpensOnScreenAndReopensAtItsSavedSize() {
    const QRect available = QGuiApplication::primaryScreen()->availableGeometry();
    {
      MainWindow w;
      QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
      w.show();
      QVERIFY(QTest::qWaitForWindowExposed(&w));
      QTest::qWait(100);
      QVERIFY2(
          available.contains(w.geometry()),
          qPrintable(
              QStringLiteral("%1x%2 on %3x%4").arg(w.width()).arg(w.height()).arg(available.width()).arg(available.height())));
      QVERIFY(w.width() <= available.width() * 9 / 10 + 1);
      w.resize(1000, 700);
      QTest::qWait(100);
      w.close();
    }
    MainWindow again;
    QVERIFY(again.loadRobot(QStringLiteral("rv2f")));
    again.show();
    QVERIFY(QTest::qWaitForWindowExposed(&again));
    QTest::qWait(100);
    QCOMPARE(again.size(), QSize(1000, 700));
  }

  void theJogDocksEssentialsShowWithoutScrollingAt1920x1080() {
    QSettings().remove(QStringLiteral("window"));
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.setInitialSize(QSize(1728, 934));  // 90 % of a 1920x1080 screen's available area
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.raisePanel(QStringLiteral("jog"));
    QTest::qWait(200);
    auto* jog = w.jogPanel();
    for (QWidget* c : std::initializer_list<QWidget*>{jog->eStopButton(), jog->stateLabel(), jog->homeButton(), jog->runButton(),
                                                      jog->jogButton(5, true), jog->cartesianButton(5, true)}) {
      const QRegion seen = c->visibleRegion();
      QVERIFY2(!seen.isEmpty() && seen.boundingRect().height() == c->height(), qPrintable(c->objectName()));
    }
    // The 3D view is the centre and gets most of the window.
    QVERIFY2(w.armView()->width() * w.armView()->height() > w.width() * w.height() * 2 / 5,
             qPrintable(QStringLiteral("%1x%2").arg(w.armView()->width()).arg(w.armView()->height())));
    // Every panel can be made small (nothing pins the docks open).
    for (const QString& name : w.dockNames()) {
      auto* dock = w.findChild<QDockWidget*>(name);
      QVERIFY2(
          dock->minimumSizeHint().height() < 200 && dock->minimumSizeHint().width() < 320,
          qPrintable(
              QStringLiteral("%1: %2x%3").arg(name).arg(dock->minimumSizeHint().width()).arg(dock->minimumSizeHint().height())));
    }
  }

  void theCamerasDockShowsEverythingWithoutScrolling() {
    // At the default window on a 1920x1080 and on a 1366x768 screen (90 % of the available
    // area), with the cameras running: the views, their figures, the fused table and every
    // tab's controls are there without a scroll bar.
    for (const QSize size : {QSize(1728, 934), QSize(1229, 662)}) {
      QSettings().remove(QStringLiteral("window"));
      MainWindow w;
      QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
      w.setInitialSize(size);
      w.show();
      QVERIFY(QTest::qWaitForWindowExposed(&w));
      QVERIFY(w.startVision());
      w.raisePanel(QStringLiteral("cameras"));
      auto* panel = w.cameraPanel();
      auto* fusion = panel->findChild<QLabel*>(QStringLiteral("fusionStats"));
      QTRY_VERIFY_WITH_TIMEOUT(fusion->text().contains(QStringLiteral("rounds")), 10000);
      QTest::qWait(300);
      auto* scroll = qobject_cast<QScrollArea*>(panel->parentWidget()->parentWidget());
      QVERIFY(scroll);
      const QString where = QStringLiteral("%1x%2: panel %3x%4 in %5x%6")
                                .arg(size.width())
                                .arg(size.height())
                                .arg(panel->width())
                                .arg(panel->height())
                                .arg(scroll->viewport()->width())
                                .arg(scroll->viewport()->height());
      QVERIFY2(!scroll->verticalScrollBar()->isVisible() && !scroll->horizontalScrollBar()->isVisible(), qPrintable(where));
      auto whole = [&](QWidget* c) {
        QVERIFY2(c, qPrintable(where));
        const QRegion seen = c->visibleRegion();
        QVERIFY2(!seen.isEmpty() && seen.boundingRect().size() == c->size(), qPrintable(where + QStringLiteral(" ") + c->objectName()));
      };
      for (int i = 0; i < 3; ++i) {
        whole(panel->findChild<QWidget*>(QStringLiteral("cameraImage%1").arg(i)));
        whole(panel->findChild<QLabel*>(QStringLiteral("cameraStats%1").arg(i)));
      }
      whole(panel->findChild<QWidget*>(QStringLiteral("fusedTable")));
      whole(fusion);
      auto* tabs = panel->findChild<QTabWidget*>(QStringLiteral("cameraTabs"));
      QVERIFY(tabs);
      tabs->setCurrentIndex(1);
      QTest::qWait(100);
      QVERIFY2(tabs->tabBar()->sizeHint().width() <= tabs->width(), qPrintable(where));  // no scroll arrows
      for (const char* name : {"cameraKind0", "cameraLocation1", "cameraMode2", "cameraRestart", "cameraBackground"})
        whole(panel->findChild<QWidget*>(QLatin1String(name)));
      tabs->setCurrentIndex(2);
      QTest::qWait(100);
      for (const char* name : {"overlayObjects", "overlayMask", "overlayChange", "overlayEdges", "overlayCorners", "overlayFused",
                               "syntheticObstacles", "syntheticPlace"})
        whole(panel->findChild<QWidget*>(QLatin1String(name)));
      // A refusal is shown under the views, where it is seen.
      auto* edit = panel->findChild<QLineEdit*>(QStringLiteral("syntheticObstacles"));
      edit->setText(QStringLiteral("1, 2"));
      QTest::keyClick(edit, Qt::Key_Return);
      QTest::qWait(100);
      auto* status = panel->findChild<QLabel*>(QStringLiteral("cameraStatus"));
      QVERIFY(status->text().contains(QStringLiteral("want x, y, z, r")));
      whole(status);
      QVERIFY2(!scroll->verticalScrollBar()->isVisible(), qPrintable(where));
    }
  }

  // Run by the test_main_window_hidpi entry with QT_SCALE_FACTOR=2 (skipped at 1).
  void atDevicePixelRatio2TheWindowFitsAndTextFits() {
    QSettings().remove(QStringLiteral("window"));
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    if (w.devicePixelRatioF() < 1.99) QSKIP("needs QT_SCALE_FACTOR=2 (the test_main_window_hidpi entry)");
    QTest::qWait(100);
    const QRect available = QGuiApplication::primaryScreen()->availableGeometry();
    QVERIFY(available.contains(w.geometry()));
    QCOMPARE(w.width(), available.width() * 9 / 10);
    // Fixed sizes are device-independent: the labels still fit their buttons when scaled.
    QWidget* estop = w.toolbarEStop();
    QVERIFY(estop->fontMetrics().horizontalAdvance(QStringLiteral("E-STOP")) < estop->width());
    w.raisePanel(QStringLiteral("jog"));
    QTest::qWait(100);
    QPushButton* plus = w.jogPanel()->jogButton(0, true);
    QVERIFY(plus->fontMetrics().horizontalAdvance(plus->text()) < plus->width());
    QVERIFY(w.jogPanel()->eStopButton()->fontMetrics().horizontalAdvance(w.jogPanel()->eStopButton()->text()) <
            w.jogPanel()->eStopButton()->width());
    // The 3D view renders at the doubled resolution.
    const QImage view = w.armView()->grabView();
    QVERIFY2(view.width() >= 2 * w.armView()->vtkWidget()->width() - 2, qPrintable(QString::number(view.width())));
  }

  void theViewMenuListsEveryDockAndHelpSaysWhatThisIs() {
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    const auto docks = w.findChildren<QDockWidget*>();
    QCOMPARE(docks.size(), 13);
    QCOMPARE(w.dockNames().size(), 13);
    for (QDockWidget* d : docks) QVERIFY2(w.viewMenu()->actions().contains(d->toggleViewAction()), qPrintable(d->objectName()));
    for (const char* n : {"dock_servo", "dock_io", "dock_encoders", "dock_program", "dock_replay"})
      QVERIFY2(w.dockNames().contains(QLatin1String(n)), n);
    QStringList help;
    for (QAction* a : w.helpMenu()->actions()) help << a->text();
    const QString all = help.join(QLatin1Char('|'));
    QVERIFY2(all.contains(QStringLiteral("About")) && all.contains(QStringLiteral("shortcuts")) &&
                 all.contains(QStringLiteral("manual")),
             qPrintable(all));
    const QString about = MainWindow::aboutText();
    for (const char* must : {WB_VERSION, "Qt 5", "VTK 9", "Qwt 6", "OpenCV 4", "Zwonarz", "AGH", "Licence"})
      QVERIFY2(about.contains(QLatin1String(must)), must);
    QVERIFY(MainWindow::shortcutsText().contains(QStringLiteral("Esc")));
    QVERIFY2(QFileInfo(MainWindow::manualPath()).fileName() == QStringLiteral("README.md"), qPrintable(MainWindow::manualPath()));
  }
};

WB_WIDGET_TEST_MAIN(TestMainWindow)
#include "test_main_window.moc"
