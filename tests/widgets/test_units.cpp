// SPDX-License-Identifier: Apache-2.0
// The panels' number habits: fixed decimals without a negative zero, degrees and millimetres
// with their units, and a spin box that announces a typed value outside its range instead
// of clamping it (typed as a user does, key by key, then Enter or focus out).
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTest>
#include <cmath>

#include "RangeGuard.hpp"
#include "Units.hpp"
#include "WidgetTestMain.hpp"

using namespace wb::widgets;

namespace {
void typeInto(QAbstractSpinBox* box, const QString& text) {
  box->selectAll();
  QTest::keyClicks(box, text);
  QTest::keyClick(box, Qt::Key_Return);
}
QDoubleSpinBox* bandwidthBox(QWidget* parent) {
  auto* b = new QDoubleSpinBox(parent);
  b->setRange(0.5, 100);
  b->setValue(25);
  b->setSuffix(QStringLiteral(" rad/s"));
  return b;
}
}  // namespace

class TestUnits : public QObject {
  Q_OBJECT
 private slots:
  void fixedNeverPrintsANegativeZero() {
    QCOMPARE(fixed(-0.004, 2), QStringLiteral("0.00"));
    QCOMPARE(fixed(-0.0, 1), QStringLiteral("0.0"));
    QCOMPARE(fixed(-0.4, 0), QStringLiteral("0"));
    QCOMPARE(fixed(-0.006, 2), QStringLiteral("-0.01"));
    QCOMPARE(fixed(1.0, 3), QStringLiteral("1.000"));
    QCOMPARE(fixed(12.3456, 2), QStringLiteral("12.35"));
    QCOMPARE(fixed(std::nan(""), 2), QStringLiteral("nan"));
  }

  void degreesAndMillimetresCarryTheirUnit() {
    QCOMPARE(degrees(M_PI / 2), QStringLiteral("90.0°"));
    QCOMPARE(degrees(-1e-5, 2), QStringLiteral("0.00°"));
    QCOMPARE(degrees(-M_PI, 0), QStringLiteral("-180°"));
    QCOMPARE(mm(0.0123), QStringLiteral("12.3 mm"));
    QCOMPARE(mm(-0.00001, 2), QStringLiteral("-0.01 mm"));
    QCOMPARE(mm(-0.000001, 2), QStringLiteral("0.00 mm"));
  }

  void qtAloneClampsATypedValueSilently() {
    // What the guard is for: without it, 100000 typed becomes the maximum and nobody is told.
    QWidget w;
    auto* box = bandwidthBox(&w);
    w.show();
    typeInto(box, QStringLiteral("100000"));
    QCOMPARE(box->value(), 100.0);
  }

  void aValueAboveTheRangeIsAnnouncedAndThePreviousKept() {
    QWidget w;
    auto* box = bandwidthBox(&w);
    auto* label = new QLabel(&w);
    RangeGuard* g = RangeGuard::attach(box, QStringLiteral("Bandwidth"), label);
    QSignalSpy rejected(g, &RangeGuard::rejected);
    QSignalSpy changed(box, qOverload<double>(&QDoubleSpinBox::valueChanged));
    w.show();
    typeInto(box, QStringLiteral("100000"));
    QCOMPARE(rejected.count(), 1);
    const QString m = label->text();
    QVERIFY2(m.contains(QStringLiteral("Bandwidth")) && m.contains(QStringLiteral("100000 rad/s")) &&
                 m.contains(QStringLiteral("0.50")) && m.contains(QStringLiteral("100.00 rad/s")) &&
                 m.contains(QStringLiteral("kept 25.00 rad/s")),
             qPrintable(m));
    QCOMPARE(box->value(), 25.0);
    QCOMPARE(changed.count(), 0);
    QCOMPARE(box->text(), QStringLiteral("25.00 rad/s"));
    // Below the minimum, and on focus out rather than Enter.
    box->selectAll();
    QTest::keyClicks(box, QStringLiteral("0.1"));
    QFocusEvent out(QEvent::FocusOut, Qt::TabFocusReason);
    QCoreApplication::sendEvent(box, &out);
    QCOMPARE(rejected.count(), 2);
    QVERIFY2(label->text().contains(QStringLiteral("0.1 rad/s is outside")), qPrintable(label->text()));
    QCOMPARE(box->value(), 25.0);
    // A value inside the range goes through as usual, and says nothing.
    typeInto(box, QStringLiteral("40"));
    QCOMPARE(box->value(), 40.0);
    QCOMPARE(rejected.count(), 2);
  }

  void integerBoxesToo() {
    QWidget w;
    auto* box = new QSpinBox(&w);
    box->setRange(1, 6);
    box->setValue(2);
    box->setPrefix(QStringLiteral("joint "));
    RangeGuard g(box, QStringLiteral("Plot"));
    w.show();
    typeInto(box, QStringLiteral("9"));
    QCOMPARE(box->value(), 2);
    QVERIFY2(g.lastMessage().contains(QStringLiteral("Plot: joint 9 is outside joint 1 … joint 6")), qPrintable(g.lastMessage()));
  }
};

WB_WIDGET_TEST_MAIN(TestUnits)
#include "test_units.moc"
