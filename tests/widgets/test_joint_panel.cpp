// SPDX-License-Identifier: Apache-2.0
#include <QApplication>
#include <QDoubleSpinBox>
#include <QWheelEvent>
#include <QPushButton>
#include <QSignalSpy>
#include <QSlider>
#include <QTest>
#include <cmath>

#include "JointPanel.hpp"
#include "WidgetTestMain.hpp"
#include "model/RobotLoader.hpp"

using wb::widgets::JointPanel;

class TestJointPanel : public QObject {
  Q_OBJECT
 private slots:
  void rowsFollowTheRobotLimits() {
    JointPanel p;
    const auto m = wb::model::loadRobot("rv2f");
    p.setRobot(m);
    for (int i = 0; i < 6; ++i) {
      QCOMPARE(p.spinBox(i)->suffix(), QStringLiteral(" °"));
      QVERIFY(std::abs(p.spinBox(i)->maximum() - m.joints[i].limits.max * 180 / M_PI) <= 0.005);  // 2 decimals
      QVERIFY(std::abs(p.slider(i)->minimum() / 10.0 - m.joints[i].limits.min * 180 / M_PI) <= 0.1);
    }
    QCOMPARE(p.spinBox(2)->minimum(), 0.0);  // J3: 0..160 deg
    QVERIFY(std::abs(p.spinBox(2)->maximum() - 160.0) < 1e-3);

    const auto st = wb::model::loadRobot("stanford");
    p.setRobot(st);
    QCOMPARE(p.spinBox(2)->suffix(), QStringLiteral(" mm"));  // prismatic joint in millimetres
    QVERIFY(std::abs(p.spinBox(2)->minimum() - 304.8) < 1e-9);
    QVERIFY(std::abs(p.spinBox(2)->maximum() - 1219.2) < 1e-9);
  }

  void movingASliderEmitsSiValues() {
    JointPanel p;
    p.setRobot(wb::model::loadRobot("rv2f"));
    QSignalSpy spy(&p, &JointPanel::jointsChanged);
    p.slider(1)->setValue(300);  // 30.0 deg
    QCOMPARE(spy.count(), 1);
    const auto q = spy.takeFirst().at(0).value<QVector<double>>();
    QVERIFY(std::abs(q[1] - 30.0 * M_PI / 180) < 1e-12);
    QVERIFY(std::abs(p.spinBox(1)->value() - 30.0) < 1e-9);  // spin box follows

    // Keyboard, as a user would: PageUp moves one page (1 deg).
    p.slider(0)->setFocus();
    QTest::keyClick(p.slider(0), Qt::Key_PageUp);
    QCOMPARE(spy.count(), 1);
    QVERIFY(std::abs(p.jointValues()[0] - 1.0 * M_PI / 180) < 1e-12);
  }

  void spinBoxClampsToTheLimits() {
    JointPanel p;
    p.setRobot(wb::model::loadRobot("rv2f"));
    p.spinBox(2)->setValue(500.0);  // beyond J3's 160 deg
    QVERIFY(std::abs(p.jointValues()[2] - 2.79253) < 1e-5);
    QCOMPARE(p.slider(2)->value(), p.slider(2)->maximum());
  }

  void homeButtonAndSilentUpdates() {
    JointPanel p;
    const auto m = wb::model::loadRobot("rv2f");
    p.setRobot(m);
    QSignalSpy spy(&p, &JointPanel::jointsChanged);
    p.setJointValues({0.1, 0.2, 0.3, 0.4, 0.5, 0.6});
    QCOMPARE(spy.count(), 0);  // programmatic updates (the engine's feedback) are silent
    QVERIFY(std::abs(p.spinBox(5)->value() - 0.6 * 180 / M_PI) < 1e-2);
    QTest::mouseClick(p.homeButton(), Qt::LeftButton);
    QCOMPARE(spy.count(), 1);
    const auto q = p.jointValues();
    const Eigen::VectorXd h = m.homeConfiguration();
    for (int i = 0; i < 6; ++i) QCOMPARE(q[i], h[i]);
  }

  // Live (a connected arm): only a let-go handle or a confirmed value sends a target.
  void liveSendsOnlyOnExplicitActs() {
    JointPanel p;
    p.setRobot(wb::model::loadRobot("rv2f"));
    p.resize(600, 300);
    p.show();
    QVERIFY(QTest::qWaitForWindowExposed(&p));
    p.setLive(true);
    QSignalSpy spy(&p, &JointPanel::jointsChanged);
    QSlider* s = p.slider(0);
    const int start = s->value();
    QTest::mouseClick(s, Qt::LeftButton, {}, QPoint(s->width() - 3, s->height() / 2));  // the groove
    s->setFocus();
    QTest::keyClick(s, Qt::Key_PageUp);
    QTest::keyClick(s, Qt::Key_Right);
    QTest::keyClick(s, Qt::Key_End);
    QWheelEvent wheel(QPointF(5, 5), s->mapToGlobal(QPoint(5, 5)), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                      Qt::NoScrollPhase, false);
    QApplication::sendEvent(s, &wheel);
    QWheelEvent wheel2(QPointF(5, 5), p.spinBox(0)->mapToGlobal(QPoint(5, 5)), QPoint(), QPoint(0, 120), Qt::NoButton,
                       Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(p.spinBox(0), &wheel2);
    QCOMPARE(spy.count(), 0);
    QCOMPARE(s->value(), start);  // back where the arm is
    QCOMPARE(p.spinBox(0)->value(), 0.0);
    // The same keys off line do move the model: the check above can see a change.
    p.setLive(false);
    QTest::keyClick(s, Qt::Key_PageUp);
    QCOMPARE(spy.count(), 1);
    p.setJointValues(QVector<double>(6, 0.0));
    p.setLive(true);
    spy.clear();
    // A drag: nothing while held, the target when let go.
    s->setSliderDown(true);
    s->setValue(250);
    QCOMPARE(spy.count(), 0);
    QVERIFY(std::abs(p.spinBox(0)->value() - 25.0) < 1e-9);  // the target is shown
    s->setSliderDown(false);
    QCOMPARE(spy.count(), 1);
    QVERIFY(std::abs(spy.takeFirst().at(0).value<QVector<double>>()[0] - 25.0 * M_PI / 180) < 1e-12);
    // A typed value: sent on Enter, not per keystroke or arrow step.
    QDoubleSpinBox* spin = p.spinBox(1);
    spin->setFocus();
    spin->selectAll();
    QTest::keyClicks(spin, QStringLiteral("30"));
    QCOMPARE(spy.count(), 0);
    QTest::keyClick(spin, Qt::Key_Return);
    QCOMPARE(spy.count(), 1);
    QVERIFY(std::abs(spy.takeFirst().at(0).value<QVector<double>>()[1] - 30.0 * M_PI / 180) < 1e-12);
    QTest::keyClick(spin, Qt::Key_Up);  // an arrow step is shown, sent only when confirmed
    QCOMPARE(spy.count(), 0);
    QTest::keyClick(spin, Qt::Key_Return);
    QCOMPARE(spy.count(), 1);
  }

  void aTypedValueBeyondTheLimitsIsRefusedByName() {
    JointPanel p;
    p.setRobot(wb::model::loadRobot("rv2f"));
    p.show();
    QVERIFY(QTest::qWaitForWindowExposed(&p));
    p.setLive(true);
    QSignalSpy spy(&p, &JointPanel::jointsChanged);
    QDoubleSpinBox* j3 = p.spinBox(2);
    const double before = j3->value();
    j3->setFocus();
    j3->selectAll();
    QTest::keyClicks(j3, QStringLiteral("500"));
    QTest::keyClick(j3, Qt::Key_Return);
    QCOMPARE(spy.count(), 0);  // no move to the 160 deg limit
    QVERIFY2(p.message().contains(QStringLiteral("500")) && p.message().contains(QStringLiteral("160")), qPrintable(p.message()));
    QCOMPARE(j3->value(), before);  // the value from before stays
  }

  void lockedRefusesEveryChangeAndSaysWhy() {
    JointPanel p;
    p.setRobot(wb::model::loadRobot("rv2f"));
    p.setLive(true);
    p.setLocked(QStringLiteral("Stopped (E-stop): Reset first"));
    QSignalSpy spy(&p, &JointPanel::jointsChanged);
    for (int i = 0; i < 6; ++i) {
      QVERIFY(!p.slider(i)->isEnabled());
      QVERIFY(!p.spinBox(i)->isEnabled());
      QCOMPARE(p.spinBox(i)->toolTip(), QStringLiteral("Stopped (E-stop): Reset first"));
    }
    QVERIFY(!p.homeButton()->isEnabled());
    p.home();
    QCOMPARE(spy.count(), 0);
    p.setLocked(QString());
    QVERIFY(p.slider(0)->isEnabled());
    QVERIFY(p.spinBox(0)->toolTip().contains(QStringLiteral("range")));
  }
};

WB_WIDGET_TEST_MAIN(TestJointPanel)
#include "test_joint_panel.moc"
