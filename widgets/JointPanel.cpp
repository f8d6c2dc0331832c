// SPDX-License-Identifier: Apache-2.0
#include "JointPanel.hpp"
#include "RangeGuard.hpp"

#include <QCoreApplication>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QLabel>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <cmath>

namespace wb::widgets {

JointPanel::JointPanel(QWidget* parent) : QWidget(parent) {
  auto* outer = new QVBoxLayout(this);
  grid_ = new QGridLayout;
  outer->addLayout(grid_);
  message_ = new QLabel(this);
  message_->setObjectName(QStringLiteral("jointMessage"));
  message_->setWordWrap(true);
  message_->setStyleSheet(QStringLiteral("color: #b71c1c"));
  outer->addWidget(message_);
  home_ = new QPushButton(tr("Home"), this);
  home_->setToolTip(tr("Move every joint to the robot's home configuration"));
  outer->addWidget(home_);
  outer->addStretch(1);
  connect(home_, &QPushButton::clicked, this, &JointPanel::home);
}

JointPanel::~JointPanel() {
  // The boxes outlive our members (QWidget deletes children last) and a box losing the focus
  // as it goes emits editingFinished.
  for (auto& r : rows_) {
    r.spin->disconnect(this);
    r.slider->disconnect(this);
  }
}

bool JointPanel::isEditing() const {
  for (const auto& r : rows_)
    if (r.slider->isSliderDown() || r.spin->hasFocus()) return true;
  return false;
}

void JointPanel::setRobot(const model::RobotModel& m) {
  while (QLayoutItem* item = grid_->takeAt(0)) {
    delete item->widget();
    delete item;
  }
  rows_.clear();
  tips_.clear();
  const Eigen::VectorXd h = m.homeConfiguration();
  home_q_ = QVector<double>(h.data(), h.data() + h.size());
  q_ = home_q_;
  for (int i = 0; i < m.dof(); ++i) {
    const model::Joint& j = m.joints[i];
    Row row;
    row.toDisplay = j.revolute() ? 180.0 / M_PI : 1000.0;
    const QString unit = j.revolute() ? QStringLiteral(" °") : QStringLiteral(" mm");
    const double lo = j.limits.min * row.toDisplay, hi = j.limits.max * row.toDisplay;

    auto* name = new QLabel(QString::fromStdString(j.name), this);
    row.slider = new QSlider(Qt::Horizontal, this);
    row.slider->setRange(static_cast<int>(std::ceil(lo * kSliderSteps)), static_cast<int>(std::floor(hi * kSliderSteps)));
    row.slider->setMinimumWidth(160);
    row.slider->setObjectName(QStringLiteral("slider_%1").arg(i));
    row.spin = new QDoubleSpinBox(this);
    row.spin->setRange(lo, hi);
    row.spin->setDecimals(2);
    row.spin->setSuffix(unit);
    row.spin->setSingleStep(j.revolute() ? 1.0 : 5.0);
    row.spin->setKeyboardTracking(false);
    row.spin->setObjectName(QStringLiteral("spin_%1").arg(i));
    auto* range = new QLabel(QStringLiteral("[%1, %2]%3").arg(lo, 0, 'f', 1).arg(hi, 0, 'f', 1).arg(unit), this);
    range->setStyleSheet(QStringLiteral("color: gray"));
    const QString tip = tr("%1 (%2), range %3")
                            .arg(QString::fromStdString(j.name), j.revolute() ? tr("revolute") : tr("prismatic"), range->text());
    row.slider->setToolTip(tip);
    row.spin->setToolTip(tip);
    tips_.push_back(tip);
    // A typed value beyond the limits is refused by name, not clamped into a move to the limit.
    RangeGuard::attach(row.spin, QString::fromStdString(j.name), message_);
    row.slider->installEventFilter(this);
    row.spin->installEventFilter(this);
    grid_->addWidget(name, i, 0);
    grid_->addWidget(row.slider, i, 1);
    grid_->addWidget(row.spin, i, 2);
    grid_->addWidget(range, i, 3);
    rows_.push_back(row);

    connect(row.slider, &QSlider::valueChanged, this, [this, i](int v) { setFromDisplay(i, v / kSliderSteps, true); });
    connect(row.slider, &QSlider::sliderReleased, this, [this, i] {
      if (!live_ || !lockReason_.isEmpty()) return;
      Row& r = rows_[i];
      {
        const QSignalBlocker b(r.spin);
        r.spin->setValue(r.slider->value() / kSliderSteps);
      }
      q_[i] = r.spin->value() / r.toDisplay;  // the let-go handle is the target
      emit jointsChanged(q_);
    });
    connect(row.spin, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            [this, i](double v) { setFromDisplay(i, v, false); });
    connect(row.spin, &QDoubleSpinBox::editingFinished, this, [this, i] { commitSpin(i); });
  }
  setJointValues(q_);
  applyLock();
}

QString JointPanel::message() const { return message_->text(); }

void JointPanel::setLive(bool live) {
  live_ = live;
  setJointValues(q_);  // drop anything half-edited
}

void JointPanel::setLocked(const QString& reason) {
  if (reason == lockReason_) return;
  lockReason_ = reason;
  if (!reason.isEmpty()) setJointValues(q_);
  applyLock();
}

void JointPanel::applyLock() {
  const bool locked = !lockReason_.isEmpty();
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    rows_[i].slider->setEnabled(!locked);
    rows_[i].spin->setEnabled(!locked);
    rows_[i].slider->setToolTip(locked ? lockReason_ : tips_[i]);
    rows_[i].spin->setToolTip(locked ? lockReason_ : tips_[i]);
  }
  home_->setEnabled(!locked);
  home_->setToolTip(locked ? lockReason_ : tr("Move every joint to the robot's home configuration"));
}

bool JointPanel::eventFilter(QObject* o, QEvent* e) {
  // Live, the wheel over a slider or a spin box would command a move nobody meant.
  if (live_ && e->type() == QEvent::Wheel) {
    QCoreApplication::sendEvent(this, e);  // the panel ignores it, so the scroll area around it scrolls
    return true;
  }
  return QWidget::eventFilter(o, e);
}

void JointPanel::commitSpin(int i) {
  if (!live_ || !lockReason_.isEmpty()) return;
  Row& r = rows_[i];
  const double target = r.spin->value() / r.toDisplay;
  if (std::abs(target - q_[i]) < 1e-12) return;
  q_[i] = target;
  emit jointsChanged(q_);
}

void JointPanel::setJointValues(const QVector<double>& q) {
  for (int i = 0; i < static_cast<int>(rows_.size()) && i < q.size(); ++i) {
    q_[i] = q[i];
    const QSignalBlocker b1(rows_[i].slider), b2(rows_[i].spin);
    rows_[i].spin->setValue(q[i] * rows_[i].toDisplay);
    rows_[i].slider->setValue(static_cast<int>(std::lround(q[i] * rows_[i].toDisplay * kSliderSteps)));
  }
}

void JointPanel::setFromDisplay(int i, double shown, bool fromSlider) {
  Row& r = rows_[i];
  if (!lockReason_.isEmpty()) {
    setJointValues(q_);
    return;
  }
  if (live_) {
    const QSignalBlocker b1(r.slider), b2(r.spin);
    if (fromSlider && !r.slider->isSliderDown()) {
      // A groove click or an arrow key: back to where the arm is, nothing sent.
      r.slider->setValue(static_cast<int>(std::lround(q_[i] * r.toDisplay * kSliderSteps)));
      return;
    }
    if (fromSlider) r.spin->setValue(shown);  // the target shown while the handle is dragged
    else r.slider->setValue(static_cast<int>(std::lround(shown * kSliderSteps)));
    return;  // a spin box sends on Enter or when left (commitSpin)
  }
  {
    const QSignalBlocker b1(r.slider), b2(r.spin);
    if (fromSlider) r.spin->setValue(shown);
    else r.slider->setValue(static_cast<int>(std::lround(shown * kSliderSteps)));
  }
  q_[i] = r.spin->value() / r.toDisplay;  // the spin box has clamped to the limits
  emit jointsChanged(q_);
}

void JointPanel::home() {
  if (!lockReason_.isEmpty()) return;
  setJointValues(home_q_);
  emit jointsChanged(q_);
}

}  // namespace wb::widgets
