#include "JointPanel.hpp"

#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QVBoxLayout>
#include <cmath>

namespace wb::widgets {

JointPanel::JointPanel(QWidget* parent) : QWidget(parent) {
  auto* outer = new QVBoxLayout(this);
  grid_ = new QGridLayout;
  outer->addLayout(grid_);
  home_ = new QPushButton(tr("Home"), this);
  home_->setToolTip(tr("Move every joint to the robot's home configuration"));
  outer->addWidget(home_);
  outer->addStretch(1);
  connect(home_, &QPushButton::clicked, this, &JointPanel::home);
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
    const QString tip = tr("%1 (%2), range %3").arg(QString::fromStdString(j.name),
                                                     j.revolute() ? tr("revolute") : tr("prismatic"), range->text());
    row.slider->setToolTip(tip);
    row.spin->setToolTip(tip);
    grid_->addWidget(name, i, 0);
    grid_->addWidget(row.slider, i, 1);
    grid_->addWidget(row.spin, i, 2);
    grid_->addWidget(range, i, 3);
    rows_.push_back(row);

    connect(row.slider, &QSlider::valueChanged, this, [this, i](int v) { setFromDisplay(i, v / kSliderSteps, true); });
    connect(row.spin, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            [this, i](double v) { setFromDisplay(i, v, false); });
  }
  setJointValues(q_);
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
  {
    const QSignalBlocker b1(r.slider), b2(r.spin);
    if (fromSlider) r.spin->setValue(shown);
    else r.slider->setValue(static_cast<int>(std::lround(shown * kSliderSteps)));
  }
  q_[i] = r.spin->value() / r.toDisplay;  // the spin box has clamped to the limits
  emit jointsChanged(q_);
}

void JointPanel::home() {
  setJointValues(home_q_);
  emit jointsChanged(q_);
}

}  // namespace wb::widgets
