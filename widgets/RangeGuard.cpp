// SPDX-License-Identifier: Apache-2.0
#include "RangeGuard.hpp"

#include <QDoubleSpinBox>
#include <QEvent>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QSpinBox>
#include <QValidator>
#include <cmath>

namespace wb::widgets {

/// The box's own validator, except that a number outside the range is Intermediate rather
/// than Invalid: the keystroke is kept, so the guard sees what was typed.
class RangeGuardValidator : public QValidator {
 public:
  RangeGuardValidator(const QValidator* inner, RangeGuard* guard) : QValidator(guard), inner_(inner), guard_(guard) {}
  State validate(QString& input, int& pos) const override {
    const State s = inner_ ? inner_->validate(input, pos) : Acceptable;
    double v = 0;
    if (s == Invalid && guard_->parse(input, v) && guard_->outside(v)) return Intermediate;
    return s;
  }
  void fixup(QString& input) const override {
    if (inner_) inner_->fixup(input);
  }

 private:
  const QValidator* inner_;
  RangeGuard* guard_;
};

RangeGuard::RangeGuard(QAbstractSpinBox* box, const QString& field)
    : QObject(box), box_(box), dbox_(qobject_cast<QDoubleSpinBox*>(box)), ibox_(qobject_cast<QSpinBox*>(box)),
      edit_(box->findChild<QLineEdit*>()), field_(field) {
  box_->setKeyboardTracking(false);  // the value before the edit stays until the edit is judged
  box_->installEventFilter(this);
  if (edit_) edit_->setValidator(new RangeGuardValidator(edit_->validator(), this));
}

RangeGuard* RangeGuard::attach(QAbstractSpinBox* box, const QString& field, QLabel* label) {
  auto* g = new RangeGuard(box, field);
  if (label) connect(g, &RangeGuard::rejected, label, &QLabel::setText);
  return g;
}

double RangeGuard::minimum() const { return dbox_ ? dbox_->minimum() : ibox_ ? ibox_->minimum() : -INFINITY; }
double RangeGuard::maximum() const { return dbox_ ? dbox_->maximum() : ibox_ ? ibox_->maximum() : INFINITY; }
bool RangeGuard::outside(double v) const { return v < minimum() || v > maximum(); }

bool RangeGuard::parse(QString text, double& value) const {
  const QString prefix = dbox_ ? dbox_->prefix() : ibox_ ? ibox_->prefix() : QString();
  const QString suffix = dbox_ ? dbox_->suffix() : ibox_ ? ibox_->suffix() : QString();
  if (!prefix.isEmpty() && text.startsWith(prefix)) text.remove(0, prefix.size());
  if (!suffix.isEmpty() && text.endsWith(suffix)) text.chop(suffix.size());
  text = text.trimmed();
  text.remove(box_->locale().groupSeparator());
  if (text.isEmpty()) return false;
  bool ok = false;
  value = box_->locale().toDouble(text, &ok);
  if (!ok) value = QLocale::c().toDouble(text, &ok);
  return ok && std::isfinite(value);
}

QString RangeGuard::shown(double v) const {
  if (dbox_) return dbox_->prefix() + dbox_->textFromValue(v) + dbox_->suffix();
  if (ibox_) return ibox_->prefix() + QString::number(static_cast<int>(v)) + ibox_->suffix();
  return QString::number(v);
}

void RangeGuard::check() {
  if (!edit_) return;
  const QString text = edit_->displayText();
  if (!box_->specialValueText().isEmpty() && text == box_->specialValueText()) return;
  double v = 0;
  if (!parse(text, v) || !outside(v)) return;  // in range or not a number: the box's own rules
  const double kept = dbox_ ? dbox_->value() : ibox_ ? ibox_->value() : 0.0;
  const QString prefix = dbox_ ? dbox_->prefix() : ibox_ ? ibox_->prefix() : QString();
  const QString suffix = dbox_ ? dbox_->suffix() : ibox_ ? ibox_->suffix() : QString();
  QString typed = text.trimmed();
  if (!typed.startsWith(prefix)) typed.prepend(prefix);
  if (!typed.endsWith(suffix)) typed.append(suffix);
  last_ = tr("%1: %2 is outside %3 … %4; kept %5.")
              .arg(field_, typed.trimmed(), shown(minimum()).trimmed(), shown(maximum()).trimmed(), shown(kept).trimmed());
  // Back to the value from before the edit, before the box clamps the text itself.
  if (dbox_) dbox_->setValue(kept);
  else if (ibox_) ibox_->setValue(static_cast<int>(kept));
  edit_->setText(shown(kept));
  emit rejected(last_);
}

bool RangeGuard::eventFilter(QObject* watched, QEvent* event) {
  if (watched == box_) {
    if (event->type() == QEvent::KeyPress) {
      const int key = static_cast<QKeyEvent*>(event)->key();
      if (key == Qt::Key_Return || key == Qt::Key_Enter) check();
    } else if (event->type() == QEvent::FocusOut) {
      check();
    }
  }
  return QObject::eventFilter(watched, event);
}

}  // namespace wb::widgets
