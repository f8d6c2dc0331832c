#include <QComboBox>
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
#include "JointPanel.hpp"
#include "MainWindow.hpp"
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
    w.jointPanel()->slider(1)->setValue(300);               // J2 to 30 deg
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
};

WB_WIDGET_TEST_MAIN(TestMainWindow)
#include "test_main_window.moc"
