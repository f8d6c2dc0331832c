// SPDX-License-Identifier: Apache-2.0
// The Cameras panel in the real window with no camera attached: three live synthetic views,
// an obstacle placed in the synthetic cell shows in the overlays, in the fused table and as
// a sphere in the 3D view; a replayed image folder as one camera's source; bad input (a
// malformed obstacle, a wrong mode, a missing device or folder) named and changing nothing.
// WB_SCREENSHOT_DIR, when set, receives PNGs of the panel and the window.
#include <QCheckBox>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <opencv2/imgcodecs.hpp>

#include "ArmView.hpp"
#include "CameraPanel.hpp"
#include "MainWindow.hpp"
#include "VisionBridge.hpp"
#include "WidgetTestMain.hpp"
#include "vision/CameraFile.hpp"
#include "vision/SyntheticScene.hpp"

using wb::app::MainWindow;
using wb::widgets::CameraPanel;

namespace {
/// Yellow object-box pixels in a composed view.
int yellowPixels(const QImage& img) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = img.pixelColor(x, y);
      if (c.red() > 220 && c.green() > 200 && c.blue() < 80) ++n;
    }
  return n;
}
bool near(const QVector4D& s, double x, double y, double z, double tol) {
  return std::abs(s.x() - x) < tol && std::abs(s.y() - y) < tol && std::abs(s.z() - z) < tol;
}
void shoot(QWidget* w, const char* name) {
  const QByteArray dir = qgetenv("WB_SCREENSHOT_DIR");
  if (!dir.isEmpty()) w->grab().save(QString::fromLocal8Bit(dir) + QLatin1Char('/') + QLatin1String(name));
}
}  // namespace

class TestCameraPanel : public QObject {
  Q_OBJECT
 private slots:
  void syntheticViewsDetectAPlacedObstacle() {
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.raisePanel(QStringLiteral("cameras"));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.resize(1500, 950);
    QVERIFY(w.startVision());
    CameraPanel* p = w.cameraPanel();
    QTRY_COMPARE_WITH_TIMEOUT(p->viewCount(), 3, 5000);
    // The panel's default obstacle (0.35, 0.25, 0.06, r 0.05) is seen by every camera.
    QTRY_VERIFY_WITH_TIMEOUT(p->view(0).boxes.size() == 1 && p->view(1).boxes.size() == 1 && p->view(2).boxes.size() == 1, 5000);
    QTRY_COMPARE_WITH_TIMEOUT(p->fusedCount(), 1, 5000);
    for (int i = 0; i < 3; ++i) {
      QVERIFY(!p->view(i).image.isNull());
      QCOMPARE(p->view(i).image.width(), 320);
      QVERIFY2(yellowPixels(p->renderedView(i)) > 20, "the object's box is drawn over the view");
      QVERIFY(!p->view(i).armMask.isNull());
    }

    // Place a second obstacle: it appears in every view, in the table and in 3D.
    auto* edit = p->findChild<QLineEdit*>(QStringLiteral("syntheticObstacles"));
    edit->setText(QStringLiteral("0.35, 0.25, 0.06, 0.05; 0.55, -0.3, 0.05, 0.04"));
    QTest::mouseClick(p->findChild<QPushButton*>(QStringLiteral("syntheticPlace")), Qt::LeftButton);
    QTRY_COMPARE_WITH_TIMEOUT(w.vision()->fusedSpheres().size(), 2, 5000);
    QTRY_COMPARE_WITH_TIMEOUT(w.armView()->fusedObstacleCount(), 2, 5000);
    QTRY_VERIFY_WITH_TIMEOUT(p->view(0).boxes.size() == 2, 5000);
    bool found = false;
    for (const auto& s : w.vision()->fusedSpheres()) found = found || near(s, 0.55, -0.3, 0.05, 0.01);
    QVERIFY2(found, "the placed sphere is fused within 1 cm of where it is");
    auto* table = p->findChild<QTableWidget*>(QStringLiteral("fusedTable"));
    QCOMPARE(table->rowCount(), 2);
    QCOMPARE(w.armView()->frustumCount(), 3);
    QTest::qWait(300);
    shoot(p, "camera-panel.png");
    shoot(&w, "workbench-cameras.png");

    // The overlays can be toggled: with objects off, no boxes are drawn.
    auto* objects = p->findChild<QCheckBox*>(QStringLiteral("overlayObjects"));
    objects->setChecked(false);
    QTRY_COMPARE(yellowPixels(p->renderedView(0)), 0);
    objects->setChecked(true);

    // A malformed obstacle is refused, named, and the cell keeps its two.
    edit->setText(QStringLiteral("0.35, 0.25, 0.06"));
    QTest::mouseClick(p->findChild<QPushButton*>(QStringLiteral("syntheticPlace")), Qt::LeftButton);
    auto* status = p->findChild<QLabel*>(QStringLiteral("cameraStatus"));
    QVERIFY2(status->text().contains(QStringLiteral("obstacle 1: want x, y, z, r")), qPrintable(status->text()));
    QTest::qWait(300);
    QCOMPARE(w.vision()->fusedSpheres().size(), 2);
  }

  void badSourcesAreNamedAndChangeNothing() {
    QTemporaryDir dir;  // outlives the window: the replay reads it until the cameras stop
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.startVision());
    CameraPanel* p = w.cameraPanel();
    auto* status = p->findChild<QLabel*>(QStringLiteral("cameraStatus"));
    auto* restart = p->findChild<QPushButton*>(QStringLiteral("cameraRestart"));
    QTRY_VERIFY_WITH_TIMEOUT(p->viewCount() == 3 && p->view(0).frames > 0, 5000);

    // A wrong mode: named, the running cameras untouched.
    p->findChild<QComboBox*>(QStringLiteral("cameraMode1"))->setCurrentText(QStringLiteral("fast"));
    QTest::mouseClick(restart, Qt::LeftButton);
    QVERIFY2(status->text().contains(QStringLiteral("mode 'fast' is not WxH@fps")), qPrintable(status->text()));
    QVERIFY(w.vision()->running());
    const quint64 before = p->view(0).frames;
    QTRY_VERIFY_WITH_TIMEOUT(p->view(0).frames > before, 3000);
    p->findChild<QComboBox*>(QStringLiteral("cameraMode1"))->setCurrentText(QStringLiteral("320x240@50"));

    // A USB camera that is not there: that camera is named, the other two keep fusing.
    auto* kind0 = p->findChild<QComboBox*>(QStringLiteral("cameraKind0"));
    auto* loc0 = p->findChild<QLineEdit*>(QStringLiteral("cameraLocation0"));
    QVERIFY(kind0->findText(QStringLiteral("v4l2")) >= 0);
    kind0->setCurrentText(QStringLiteral("v4l2"));
    loc0->setText(QStringLiteral("/dev/video97"));
    QTest::mouseClick(restart, Qt::LeftButton);
    QVERIFY2(status->text().contains(QStringLiteral("/dev/video97 does not exist")), qPrintable(status->text()));
    QVERIFY(w.vision()->running());
    QTRY_COMPARE_WITH_TIMEOUT(w.vision()->fusedSpheres().size(), 1, 5000);

    // A replayed folder of images as camera 0's source.
    const auto rig = wb::vision::loadDefaultRig();
    wb::vision::SyntheticScene scene(*w.robot());
    for (int k = 0; k < 3; ++k) {  // f0, the first, is the empty cell: the replay's background
      if (k == 1) scene.spheres().push_back({Eigen::Vector3d(0.35, 0.25, 0.06), 0.05});
      QVERIFY(cv::imwrite((dir.path() + QStringLiteral("/f%1.png").arg(k)).toStdString(), scene.render(rig[0])));
    }
    kind0->setCurrentText(QStringLiteral("file"));
    loc0->setText(dir.path() + QStringLiteral("/missing"));
    QTest::mouseClick(restart, Qt::LeftButton);
    QVERIFY2(status->text().contains(QStringLiteral("does not exist")), qPrintable(status->text()));
    loc0->setText(dir.path());
    QTest::mouseClick(restart, Qt::LeftButton);
    QVERIFY2(status->text().contains(QStringLiteral("3 cameras running")), qPrintable(status->text()));
    QTRY_VERIFY_WITH_TIMEOUT(
        p->viewCount() == 3 && p->view(0).source.startsWith(QStringLiteral("file ")) && p->view(0).frames > 3, 5000);
    QTRY_VERIFY_WITH_TIMEOUT(p->view(0).boxes.size() == 1, 5000);  // f1 or f2 against f0
  }

  void liveNmpcTakesTheCamerasObstacles() {
    MainWindow w;
    QVERIFY(w.loadRobot(QStringLiteral("rv2f")));
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.connectEngine(QStringLiteral("sim")));
    QVERIFY(w.startVision());
    QTRY_COMPARE_WITH_TIMEOUT(w.vision()->fusedSpheres().size(), 1, 5000);
    QVERIFY(w.vision()->feed() != nullptr);
    w.runNmpcLive(QStringLiteral("lm"), QStringLiteral("none"), {});
    QVERIFY2(w.statusBar()->currentMessage().contains(QStringLiteral("avoiding what the cameras see")),
             qPrintable(w.statusBar()->currentMessage()));
  }
};

WB_WIDGET_TEST_MAIN(TestCameraPanel)
#include "test_camera_panel.moc"
