// SPDX-License-Identifier: Apache-2.0
#include "JogPanel.hpp"
#include "Units.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>
#include <QSignalBlocker>
#include <algorithm>
#include <cmath>

namespace wb::widgets {

namespace {
QPushButton* jogButton(const QString& text, const QString& name, QWidget* parent) {
  auto* b = new QPushButton(text, parent);
  b->setObjectName(name);
  b->setFixedWidth(40);
  b->setAutoRepeat(false);
  return b;
}
}  // namespace

JogPanel::JogPanel(QWidget* parent) : QWidget(parent) {
  auto* outer = new QVBoxLayout(this);

  estop_ = new QPushButton(tr("E-STOP  (Esc)"), this);
  estop_->setObjectName(QStringLiteral("estop"));
  estop_->setMinimumHeight(44);
  estop_->setStyleSheet(QStringLiteral("QPushButton { background: #c62828; color: white; font-weight: bold; font-size: 15px; }"));
  estop_->setToolTip(tr("Stop commanding motion now (the engine holds the last command within one cycle)"));
  reset_ = new QPushButton(tr("Reset stop"), this);
  reset_->setObjectName(QStringLiteral("resetStop"));
  reset_->setToolTip(tr("Acknowledge a stop: hold position and accept motion commands again"));
  reset_->setEnabled(false);
  auto* stopRow = new QHBoxLayout;
  stopRow->addWidget(estop_, 3);
  stopRow->addWidget(reset_, 1);
  outer->addLayout(stopRow);
  stop_ = new QLabel(this);
  stop_->setObjectName(QStringLiteral("stopReason"));
  stop_->setWordWrap(true);
  stop_->setStyleSheet(QStringLiteral("color: #c62828; font-weight: bold"));
  outer->addWidget(stop_);

  auto* conn = new QGroupBox(tr("Connection"), this);
  auto* cf = new QFormLayout(conn);
  link_ = new QComboBox(conn);
  link_->addItem(tr("Simulated arm (in process)"), QStringLiteral("sim"));
  link_->addItem(tr("MELFA controller (UDP, Mxt)"), QStringLiteral("melfa"));
  address_ = new QLineEdit(QStringLiteral("127.0.0.1:10000"), conn);
  address_->setToolTip(tr("Controller address:port (melfa-sim listens on 127.0.0.1:10000 by default)"));
  address_->setEnabled(false);
  period_ = new QComboBox(conn);
  period_->addItem(tr("3.5 ms (CR800-R/D)"), 3.5e-3);
  period_->addItem(tr("7.11 ms (CR750, CR800-Q)"), 7.11e-3);
  connect_ = new QPushButton(tr("Connect"), conn);
  connect_->setObjectName(QStringLiteral("connect"));
  state_ = new QLabel(tr("not connected"), conn);
  state_->setObjectName(QStringLiteral("engineState"));
  state_->setWordWrap(true);
  error_ = new QLabel(conn);
  error_->setObjectName(QStringLiteral("lastError"));
  error_->setWordWrap(true);
  error_->setStyleSheet(QStringLiteral("color: #b71c1c"));
  cf->addRow(tr("Link"), link_);
  cf->addRow(tr("Address"), address_);
  cf->addRow(tr("Period"), period_);
  cf->addRow(connect_);
  cf->addRow(tr("State"), state_);
  cf->addRow(error_);
  outer->addWidget(conn);
  connect(link_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int) { address_->setEnabled(link_->currentData().toString() == QLatin1String("melfa")); });
  connect(connect_, &QPushButton::clicked, this, [this] {
    if (connected_) {
      emit disconnectRequested();
      return;
    }
    const QString kind = link_->currentData().toString();
    const QString spec = kind == QLatin1String("sim") ? QStringLiteral("sim")
                                                      : QStringLiteral("melfa://") + address_->text().trimmed();
    emit connectRequested(spec, period_->currentData().toDouble());
  });

  auto* jog = new QGroupBox(tr("Joint jog"), this);
  auto* jl = new QVBoxLayout(jog);
  auto* opts = new QHBoxLayout;
  speed_ = new QComboBox(jog);
  speed_->setObjectName(QStringLiteral("jogSpeed"));
  for (int pct : {1, 5, 10, 25, 50, 100}) speed_->addItem(tr("%1 %").arg(pct), pct / 100.0);
  speed_->setCurrentIndex(2);
  speed_->setToolTip(tr("Jog speed, as a share of each joint's speed limit (Cartesian: of 250 mm/s, 90 °/s)"));
  step_ = new QCheckBox(tr("Step"), jog);
  step_->setObjectName(QStringLiteral("stepMode"));
  step_->setToolTip(tr("One click moves by the step size instead of moving while held"));
  stepSize_ = new QDoubleSpinBox(jog);
  stepSize_->setRange(0.01, 45);
  stepSize_->setValue(1.0);
  stepSize_->setSuffix(tr(" ° / mm"));
  opts->addWidget(new QLabel(tr("Speed"), jog));
  opts->addWidget(speed_);
  opts->addWidget(step_);
  opts->addWidget(stepSize_);
  opts->addStretch(1);
  jl->addLayout(opts);
  jointGrid_ = new QGridLayout;
  jl->addLayout(jointGrid_);
  outer->addWidget(jog);

  auto* cart = new QGroupBox(tr("Cartesian jog (tool)"), this);
  auto* cg = new QGridLayout(cart);
  frame_ = new QComboBox(cart);
  frame_->setObjectName(QStringLiteral("jogFrame"));
  frame_->addItem(tr("Base frame"));
  frame_->addItem(tr("Tool frame"));
  cg->addWidget(new QLabel(tr("Frame"), cart), 0, 0);
  cg->addWidget(frame_, 0, 1, 1, 3);
  const QString names[6] = {tr("x"), tr("y"), tr("z"), tr("roll"), tr("pitch"), tr("yaw")};
  for (int c = 0; c < 6; ++c) {
    auto* minus = widgets::jogButton(QStringLiteral("−"), QStringLiteral("cart_%1_minus").arg(c), cart);
    auto* plus = widgets::jogButton(QStringLiteral("+"), QStringLiteral("cart_%1_plus").arg(c), cart);
    const int row = 1 + c % 3, col = (c / 3) * 3;
    cg->addWidget(new QLabel(names[c], cart), row, col);
    cg->addWidget(minus, row, col + 1);
    cg->addWidget(plus, row, col + 2);
    connect(minus, &QPushButton::pressed, this, [this, c] { pressCartesian(c, -1); });
    connect(plus, &QPushButton::pressed, this, [this, c] { pressCartesian(c, +1); });
    connect(minus, &QPushButton::released, this, &JogPanel::release);
    connect(plus, &QPushButton::released, this, &JogPanel::release);
    cartesian_.emplace_back(minus, plus);
  }
  outer->addWidget(cart);

  auto* actions = new QHBoxLayout;
  home_ = new QPushButton(tr("Home"), this);
  home_->setObjectName(QStringLiteral("jogHome"));
  home_->setToolTip(tr("Move to the robot's ready pose"));
  run_ = new QPushButton(tr("Run trajectory"), this);
  run_->setObjectName(QStringLiteral("runTrajectory"));
  run_->setToolTip(tr("Move to the start of the Trajectory panel's current approximation, then follow it"));
  run_->setEnabled(false);
  record_ = new QPushButton(tr("Record..."), this);
  record_->setObjectName(QStringLiteral("record"));
  record_->setCheckable(true);
  record_->setToolTip(tr("Record every cycle to CSV (with a JSON sidecar)"));
  actions->addWidget(home_);
  actions->addWidget(run_);
  actions->addWidget(record_);
  outer->addLayout(actions);
  outer->addStretch(1);

  connect(estop_, &QPushButton::clicked, this, &JogPanel::eStop);
  connect(reset_, &QPushButton::clicked, this, &JogPanel::resetStop);
  connect(home_, &QPushButton::clicked, this, &JogPanel::homeRequested);
  connect(run_, &QPushButton::clicked, this, &JogPanel::runTrajectoryRequested);
  connect(record_, &QPushButton::toggled, this, [this](bool on) {
    record_->setText(on ? tr("Stop recording") : tr("Record..."));
    emit recordToggled(on);
  });
  repeat_ = new QTimer(this);
  repeat_->setInterval(100);  // refresh well inside the engine's 0.3 s deadman
  connect(repeat_, &QTimer::timeout, this, &JogPanel::repeat);
  setConnected(false, QString());
}

void JogPanel::setRobot(const model::RobotModel& m) {
  robot_ = &m;
  release();
  while (QLayoutItem* item = jointGrid_->takeAt(0)) {
    delete item->widget();
    delete item;
  }
  joints_.clear();
  q_ = QVector<double>(m.dof(), 0.0);
  for (int i = 0; i < m.dof(); ++i) {
    const auto& j = m.joints[static_cast<std::size_t>(i)];
    JointRow r;
    r.toDisplay = j.revolute() ? 180.0 / M_PI : 1000.0;
    auto* name = new QLabel(QString::fromStdString(j.name), this);
    r.value = new QLabel(this);
    r.value->setObjectName(QStringLiteral("jogValue_%1").arg(i));
    r.value->setMinimumWidth(90);
    r.value->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    r.minus = widgets::jogButton(QStringLiteral("−"), QStringLiteral("jog_%1_minus").arg(i), this);
    r.plus = widgets::jogButton(QStringLiteral("+"), QStringLiteral("jog_%1_plus").arg(i), this);
    const QString tip = tr("Hold to move %1 (%2 %3/s at 100 %)")
                            .arg(QString::fromStdString(j.name))
                            .arg(j.limits.velocity * r.toDisplay, 0, 'f', 0)
                            .arg(j.revolute() ? tr("°") : tr("mm"));
    r.minus->setToolTip(tip);
    r.plus->setToolTip(tip);
    jointGrid_->addWidget(name, i, 0);
    jointGrid_->addWidget(r.value, i, 1);
    jointGrid_->addWidget(r.minus, i, 2);
    jointGrid_->addWidget(r.plus, i, 3);
    connect(r.minus, &QPushButton::pressed, this, [this, i] { pressJoint(i, -1); });
    connect(r.plus, &QPushButton::pressed, this, [this, i] { pressJoint(i, +1); });
    connect(r.minus, &QPushButton::released, this, &JogPanel::release);
    connect(r.plus, &QPushButton::released, this, &JogPanel::release);
    joints_.push_back(r);
  }
  setConnected(connected_, QString());
}

double JogPanel::speedFraction() const { return speed_->currentData().toDouble(); }
bool JogPanel::stepMode() const { return step_->isChecked(); }

QPushButton* JogPanel::jogButton(int axis, bool plus) const {
  return plus ? joints_.at(static_cast<std::size_t>(axis)).plus : joints_.at(static_cast<std::size_t>(axis)).minus;
}
QPushButton* JogPanel::cartesianButton(int c, bool plus) const {
  return plus ? cartesian_.at(static_cast<std::size_t>(c)).second : cartesian_.at(static_cast<std::size_t>(c)).first;
}
QString JogPanel::stopText() const { return stop_->text(); }

void JogPanel::pressJoint(int axis, int dir) {
  if (!robot_ || !connected_ || stopped_) return;
  const auto& j = robot_->joints[static_cast<std::size_t>(axis)];
  if (stepMode()) {
    QVector<double> target = q_;
    const double step = stepSize_->value() / joints_[static_cast<std::size_t>(axis)].toDisplay;
    target[axis] = std::clamp(target[axis] + dir * step, j.limits.min, j.limits.max);
    emit moveRequested(target);
    return;
  }
  heldJoint_ = axis;
  heldCartesian_ = -1;
  heldDir_ = dir;
  repeat();
  repeat_->start();
}

void JogPanel::pressCartesian(int c, int dir) {
  if (!robot_ || !connected_ || stopped_) return;
  heldCartesian_ = c;
  heldJoint_ = -1;
  heldDir_ = dir;
  repeat();
  repeat_->start();
}

void JogPanel::repeat() {
  if (!robot_) return;
  if (heldJoint_ >= 0) {
    const auto& l = robot_->joints[static_cast<std::size_t>(heldJoint_)].limits;
    emit jogJoint(heldJoint_, heldDir_ * speedFraction() * (l.velocity > 0 ? l.velocity : 1.0));
  } else if (heldCartesian_ >= 0) {
    QVector<double> twist(6, 0.0);
    twist[heldCartesian_] = heldDir_ * speedFraction() * (heldCartesian_ < 3 ? kCartesianLinear : kCartesianAngular);
    emit jogCartesian(twist, frame_->currentIndex() == 1);
  }
}

void JogPanel::release() {
  const bool wasHeld = heldJoint_ >= 0 || heldCartesian_ >= 0;
  repeat_->stop();
  heldJoint_ = heldCartesian_ = -1;
  heldDir_ = 0;
  if (wasHeld) emit jogStopped();
}

void JogPanel::setConnected(bool connected, const QString& link) {
  connected_ = connected;
  connect_->setText(connected ? tr("Disconnect") : tr("Connect"));
  link_->setEnabled(!connected);
  period_->setEnabled(!connected);
  address_->setEnabled(!connected && link_->currentData().toString() == QLatin1String("melfa"));
  if (!connected) stopped_ = false;
  applyEnabled();
  if (!connected) {
    release();
    setRecording(false);
    state_->setText(tr("not connected"));
    stop_->clear();
    reset_->setEnabled(false);
  } else {
    state_->setText(tr("connected to %1").arg(link));
    error_->clear();
  }
}

void JogPanel::setStatus(const wb::engine::EngineStatus& s) {
  if (!connected_) return;
  QString text = tr("cycle %1 · t %2 s · controller %3\nlosses %4 · malformed %5 · stale %6 · rejected %7 · overruns %8")
                     .arg(s.cycles)
                     .arg(s.t, 0, 'f', 1)
                     .arg(QString::fromLatin1(s.controller))
                     .arg(s.timeouts)
                     .arg(s.malformed + s.implausible)
                     .arg(s.stale)
                     .arg(s.rejected)
                     .arg(s.overruns);
  if (s.linkLost) text += tr("\nlink lost");
  state_->setText(text);
  const bool stopped = s.stop != engine::StopReason::None;
  const QString why = stopped ? QString::fromLatin1(engine::stopReasonText(s.stop)) : QString();
  stop_->setText(stopped ? tr("STOPPED: %1").arg(why) : QString());
  reset_->setEnabled(stopped && !s.linkLost);
  if (stopped != stopped_ || why != stopWhy_) {
    stopped_ = stopped;
    stopWhy_ = why;
    if (stopped) release();
    applyEnabled();
  }
}

void JogPanel::applyEnabled() {
  const bool motion = connected_ && !stopped_;
  const QString why = !connected_ ? tr("Connect first: nothing to move")
                                  : tr("Stopped (%1): press Reset stop before moving again").arg(stopWhy_);
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    auto& r = joints_[i];
    const auto& j = robot_->joints[i];
    const QString tip = tr("Hold to move %1 (%2 %3/s at 100 %)")
                            .arg(QString::fromStdString(j.name))
                            .arg(j.limits.velocity * r.toDisplay, 0, 'f', 0)
                            .arg(j.revolute() ? tr("°") : tr("mm"));
    for (QPushButton* b : {r.minus, r.plus}) {
      b->setEnabled(motion);
      b->setToolTip(motion ? tip : why);
    }
  }
  for (auto& [m, p] : cartesian_) {
    for (QPushButton* b : {m, p}) {
      b->setEnabled(motion);
      b->setToolTip(motion ? tr("Hold to move the tool") : why);
    }
  }
  home_->setEnabled(motion);
  home_->setToolTip(motion ? tr("Move to the robot's ready pose") : why);
  record_->setEnabled(connected_);
  const bool run = motion && trajectoryAvailable_;
  run_->setEnabled(run);
  run_->setToolTip(run       ? tr("Move to the start of the Trajectory panel's current approximation, then follow it")
                   : !motion ? why
                             : trajectoryWhy_);
}

void JogPanel::setJointValues(const QVector<double>& q) {
  q_ = q;
  for (int i = 0; i < q.size() && i < static_cast<int>(joints_.size()); ++i) {
    const auto& r = joints_[static_cast<std::size_t>(i)];
    r.value->setText(QStringLiteral("%1 %2").arg(fixed(q[i] * r.toDisplay, 2), r.toDisplay == 1000.0 ? tr("mm") : tr("°")));
  }
}

void JogPanel::setRecording(bool on) {
  const QSignalBlocker block(record_);
  record_->setChecked(on);
  record_->setText(on ? tr("Stop recording") : tr("Record..."));
}

void JogPanel::setError(const QString& message) { error_->setText(message); }
void JogPanel::setTrajectoryAvailable(bool available, const QString& why) {
  trajectoryAvailable_ = available;
  trajectoryWhy_ = available ? QString() : why.isEmpty() ? tr("No trajectory: set one up in the Trajectory panel") : why;
  applyEnabled();
}

}  // namespace wb::widgets
