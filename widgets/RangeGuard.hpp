// SPDX-License-Identifier: Apache-2.0
#pragma once
// A spin box that says so when a typed value is outside its range, instead of Qt's silent
// fix-up (typing 100000 into a box whose maximum is 100 would show 100). The guard lets the
// out-of-range text through the box's validator, checks it when editing finishes (Enter,
// focus out) before the box interprets it, and then emits rejected() naming the field, the
// value typed and the range, and puts the value from before the edit back. It turns the box's
// keyboard tracking off, so the value changes only when an edit is finished.
#include <QObject>
#include <QString>

class QAbstractSpinBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QSpinBox;

namespace wb::widgets {

class RangeGuard : public QObject {
  Q_OBJECT
 public:
  /// Watches `box` (a QDoubleSpinBox or a QSpinBox; the guard is its child). `field` names it
  /// in the message ("Bandwidth").
  RangeGuard(QAbstractSpinBox* box, const QString& field);
  /// A guard whose messages go to `label` (red); returns it for more connections.
  static RangeGuard* attach(QAbstractSpinBox* box, const QString& field, QLabel* label);

  /// The text of the last refusal (empty before any).
  const QString& lastMessage() const { return last_; }

 signals:
  /// "Bandwidth: 100000 rad/s is outside 0.50 rad/s … 500.00 rad/s; kept 25.00 rad/s."
  void rejected(const QString& message);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  /// The number in `text` (prefix, suffix and group separators stripped); false if none.
  bool parse(QString text, double& value) const;
  double minimum() const;
  double maximum() const;
  bool outside(double v) const;
  QString shown(double v) const;  ///< as the box shows it, with prefix and suffix
  void check();

  QAbstractSpinBox* box_;
  QDoubleSpinBox* dbox_ = nullptr;
  QSpinBox* ibox_ = nullptr;
  QLineEdit* edit_ = nullptr;
  QString field_, last_;
  friend class RangeGuardValidator;
};

}  // namespace wb::widgets
