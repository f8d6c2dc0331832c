// SPDX-License-Identifier: Apache-2.0
#include "ServoMonitorPanel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QTextStream>
#include <QVBoxLayout>
#include <cmath>
#include <qwt_plot.h>
#include <qwt_plot_canvas.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_marker.h>
#include <qwt_symbol.h>

#include "PlotExport.hpp"
#include "PlotKit.hpp"

#include "FileDialogs.hpp"
#include "Units.hpp"

namespace wb::widgets {

namespace {
/// A monitor value as a person reads it: joints in degrees, pose positions in mm and its
/// angles in degrees, currents in % (the scope itself plots the controller's units).
QString withUnit(std::uint16_t type, int axis, double v) {
  const QString unit = QString::fromLatin1(link::monitorUnit(type));
  if (unit == QLatin1String("rad")) return degrees(v, 3);
  if (unit == QLatin1String("mm, rad")) return axis < 3 ? fixed(v, 2) + QStringLiteral(" mm") : degrees(v, 3);
  if (unit == QLatin1String("%")) return fixed(v, 1) + QStringLiteral(" %");
  if (unit == QLatin1String("pulse")) return fixed(v, 0) + QStringLiteral(" pulse");
  return fixed(v, 3);
}

QColor axisColour(int slot, int axis) {
  static const QColor base[8] = {QColor(21, 101, 192), QColor(239, 108, 0), QColor(46, 125, 50), QColor(198, 40, 40),
                                 QColor(106, 27, 154), QColor(0, 131, 143), QColor(93, 64, 55),  QColor(120, 120, 120)};
  QColor c = base[axis % 8];
  return slot == 0 ? c : slot == 1 ? c.lighter(135) : c.darker(140);
}
}  // namespace

ServoMonitorPanel::ServoMonitorPanel(QWidget* parent)
    : QWidget(parent), throttle_(new RedrawThrottle(this, [this] { redraw(); })) {
  auto* outer = new QHBoxLayout(this);
  auto* left = new QVBoxLayout;
  plot_ = makePlot(this, QStringLiteral("servoScope"), tr("value"));
  plot_->setMinimumSize(420, 220);
  plot_->canvas()->installEventFilter(this);
  plot_->canvas()->setToolTip(tr("Left click: cursor 1, right click: cursor 2"));
  for (int k = 0; k < 2; ++k) {
    cursor_[static_cast<std::size_t>(k)] = new QwtPlotMarker;
    cursor_[static_cast<std::size_t>(k)]->setLineStyle(QwtPlotMarker::VLine);
    cursor_[static_cast<std::size_t>(k)]->setLinePen(k == 0 ? QColor(0, 0, 0) : QColor(120, 0, 160), 1.0, Qt::DashLine);
    cursor_[static_cast<std::size_t>(k)]->setLabel(QwtText(k == 0 ? QStringLiteral("1") : QStringLiteral("2")));
    cursor_[static_cast<std::size_t>(k)]->setLabelAlignment(Qt::AlignTop | Qt::AlignRight);
  }
  triggerMarker_ = new QwtPlotMarker;
  triggerMarker_->setLineStyle(QwtPlotMarker::Cross);
  triggerMarker_->setLinePen(QColor(200, 0, 0, 120), 1.0, Qt::DotLine);
  left->addWidget(plot_, 1);
  cursorLabel_ = new QLabel(tr("Cursors: left / right click on the plot"), this);
  cursorLabel_->setObjectName(QStringLiteral("cursorReadout"));
  cursorLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  cursorLabel_->setWordWrap(true);
  left->addWidget(cursorLabel_);
  outer->addLayout(left, 1);

  auto* side = new QVBoxLayout;
  auto* slotBox = new QGroupBox(tr("Monitor slots (asked of the controller)"), this);
  auto* sg = new QGridLayout(slotBox);
  for (int k = 0; k < link::kMonitorSlots; ++k) {
    auto* box = new QComboBox(slotBox);
    box->setObjectName(QStringLiteral("slotType%1").arg(k + 1));
    for (std::uint16_t t = 0; t <= link::melfa::kFbCurrent; ++t) {
      const QString unit = QString::fromLatin1(link::monitorUnit(t));
      box->addItem(unit.isEmpty() ? QString::fromLatin1(link::melfa::dataTypeName(t))
                                  : QStringLiteral("%1 [%2]").arg(QString::fromLatin1(link::melfa::dataTypeName(t)), unit),
                   static_cast<int>(t));
    }
    box->setCurrentIndex(box->findData(static_cast<int>(link::kDefaultMonitorTypes[static_cast<std::size_t>(k)])));
    sg->addWidget(new QLabel(tr("Slot %1").arg(k + 1), slotBox), k, 0);
    sg->addWidget(box, k, 1);
    for (int a = 0; a < 8; ++a) {
      auto* cb = new QCheckBox(QStringLiteral("J%1").arg(a + 1), slotBox);
      cb->setObjectName(QStringLiteral("show_%1_%2").arg(k + 1).arg(a + 1));
      cb->setChecked(k < 2 && a < 3);
      connect(cb, &QCheckBox::toggled, this, [this] {
        drawnSerial_ = ~0ull;
        redraw();
      });
      show_[static_cast<std::size_t>(k)][static_cast<std::size_t>(a)] = cb;
      sg->addWidget(cb, k, 2 + a);
    }
    typeBox_[static_cast<std::size_t>(k)] = box;
    connect(box, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
      drawnSerial_ = ~0ull;
      emit monitorTypesChanged(monitorTypes());
    });
  }
  side->addWidget(slotBox);

  auto* trig = new QGroupBox(tr("Acquisition"), this);
  auto* tg = new QGridLayout(trig);
  mode_ = new QComboBox(trig);
  mode_->setObjectName(QStringLiteral("scopeMode"));
  mode_->addItems({tr("roll"), tr("auto trigger"), tr("normal trigger"), tr("single shot")});
  trigChannel_ = new QComboBox(trig);
  trigChannel_->setObjectName(QStringLiteral("triggerChannel"));
  edge_ = new QComboBox(trig);
  edge_->addItems({tr("rising"), tr("falling")});
  level_ = new QDoubleSpinBox(trig);
  level_->setObjectName(QStringLiteral("triggerLevel"));
  level_->setRange(-1e9, 1e9);
  level_->setDecimals(3);
  window_ = new QDoubleSpinBox(trig);
  window_->setObjectName(QStringLiteral("scopeWindow"));
  window_->setRange(0.05, 60);
  window_->setValue(2);
  window_->setSuffix(tr(" s"));
  pre_ = new QDoubleSpinBox(trig);
  pre_->setRange(0, 100);
  pre_->setValue(25);
  pre_->setSuffix(tr(" %"));
  tg->addWidget(new QLabel(tr("Mode"), trig), 0, 0);
  tg->addWidget(mode_, 0, 1);
  tg->addWidget(new QLabel(tr("Window"), trig), 0, 2);
  tg->addWidget(window_, 0, 3);
  tg->addWidget(new QLabel(tr("Trigger on"), trig), 1, 0);
  tg->addWidget(trigChannel_, 1, 1);
  tg->addWidget(new QLabel(tr("Edge"), trig), 1, 2);
  tg->addWidget(edge_, 1, 3);
  tg->addWidget(new QLabel(tr("Level"), trig), 2, 0);
  tg->addWidget(level_, 2, 1);
  tg->addWidget(new QLabel(tr("Pre-trigger"), trig), 2, 2);
  tg->addWidget(pre_, 2, 3);
  for (QObject* w : {static_cast<QObject*>(mode_), static_cast<QObject*>(trigChannel_), static_cast<QObject*>(edge_)})
    connect(static_cast<QComboBox*>(w), qOverload<int>(&QComboBox::currentIndexChanged), this, &ServoMonitorPanel::applySettings);
  for (auto* s : {level_, window_, pre_})
    connect(s, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &ServoMonitorPanel::applySettings);
  side->addWidget(trig);

  auto* buttons = new QHBoxLayout;
  freeze_ = new QPushButton(tr("Freeze"), this);
  freeze_->setObjectName(QStringLiteral("freeze"));
  freeze_->setCheckable(true);
  connect(freeze_, &QPushButton::toggled, this, [this](bool on) {
    scope_.setFrozen(on);
    redraw();
  });
  arm_ = new QPushButton(tr("Re-arm"), this);
  arm_->setToolTip(tr("Clear the capture; a single shot waits for the next trigger"));
  connect(arm_, &QPushButton::clicked, this, &ServoMonitorPanel::clear);
  auto* png = new QPushButton(tr("Export plot…"), this);
  connect(png, &QPushButton::clicked, this, [this] {
    const QString f = saveFileName(this, QStringLiteral("export"), tr("Export the scope"), QStringLiteral("servo-monitor.png"),
                                   tr("Images (*.png *.svg *.pdf)"));
    if (!f.isEmpty() && !exportPlot(f)) state_->setText(tr("Cannot write %1 (png, svg or pdf)").arg(f));
  });
  auto* csv = new QPushButton(tr("Export CSV…"), this);
  connect(csv, &QPushButton::clicked, this, [this] {
    const QString f = saveFileName(this, QStringLiteral("export"), tr("Export the frame"), QStringLiteral("servo-monitor.csv"),
                                   tr("CSV (*.csv)"));
    if (!f.isEmpty() && !exportCsv(f)) state_->setText(tr("Cannot write %1").arg(f));
  });
  for (auto* b : {freeze_, arm_, png, csv}) buttons->addWidget(b);
  side->addLayout(buttons);
  state_ = new QLabel(this);
  state_->setObjectName(QStringLiteral("scopeState"));
  state_->setWordWrap(true);
  side->addWidget(state_);
  side->addStretch(1);
  outer->addLayout(side);
  setAxisCount(6);
  applySettings();
}

void ServoMonitorPanel::setAxisCount(int n) {
  axes_ = std::clamp(n, 1, 8);
  for (int k = 0; k < link::kMonitorSlots; ++k)
    for (int a = 0; a < 8; ++a) show_[static_cast<std::size_t>(k)][static_cast<std::size_t>(a)]->setVisible(a < axes_);
  const int keep = trigChannel_->currentIndex();
  trigChannel_->blockSignals(true);
  trigChannel_->clear();
  for (int k = 0; k < link::kMonitorSlots; ++k)
    for (int a = 0; a < axes_; ++a) trigChannel_->addItem(tr("slot %1 J%2").arg(k + 1).arg(a + 1), k * 8 + a);
  trigChannel_->setCurrentIndex(keep >= 0 && keep < trigChannel_->count() ? keep : 0);
  trigChannel_->blockSignals(false);
  applySettings();
}

void ServoMonitorPanel::setMonitorTypes(const link::MonitorTypes& t) {
  for (int k = 0; k < link::kMonitorSlots; ++k) {
    QSignalBlocker b(typeBox_[static_cast<std::size_t>(k)]);
    typeBox_[static_cast<std::size_t>(k)]->setCurrentIndex(
        typeBox_[static_cast<std::size_t>(k)]->findData(static_cast<int>(t[static_cast<std::size_t>(k)])));
  }
}

link::MonitorTypes ServoMonitorPanel::monitorTypes() const {
  link::MonitorTypes t{};
  for (int k = 0; k < link::kMonitorSlots; ++k)
    t[static_cast<std::size_t>(k)] = static_cast<std::uint16_t>(typeBox_[static_cast<std::size_t>(k)]->currentData().toInt());
  return t;
}

ScopeSettings ServoMonitorPanel::settings() const { return scope_.settings(); }

void ServoMonitorPanel::setSettings(const ScopeSettings& s) {
  QSignalBlocker b1(mode_), b2(trigChannel_), b3(edge_), b4(level_), b5(window_), b6(pre_);
  mode_->setCurrentIndex(static_cast<int>(s.mode));
  trigChannel_->setCurrentIndex(std::max(0, trigChannel_->findData(s.triggerSlot * 8 + s.triggerAxis)));
  edge_->setCurrentIndex(static_cast<int>(s.edge));
  level_->setValue(s.level);
  window_->setValue(s.window);
  pre_->setValue(s.preTrigger * 100);
  applySettings();
}

void ServoMonitorPanel::applySettings() {
  ScopeSettings s;
  s.mode = static_cast<ScopeMode>(std::max(0, mode_->currentIndex()));
  const int ch = trigChannel_->currentData().toInt();
  s.triggerSlot = ch / 8;
  s.triggerAxis = ch % 8;
  s.edge = static_cast<ScopeEdge>(std::max(0, edge_->currentIndex()));
  s.level = level_->value();
  s.window = window_->value();
  s.preTrigger = pre_->value() / 100.0;
  scope_.setSettings(s);
  drawnSerial_ = ~0ull;
  redraw();
}

void ServoMonitorPanel::setChannelShown(int slot, int axis, bool on) {
  show_[static_cast<std::size_t>(slot)][static_cast<std::size_t>(axis)]->setChecked(on);
}

void ServoMonitorPanel::setFrozen(bool on) { freeze_->setChecked(on); }

void ServoMonitorPanel::clear() {
  scope_.clear();
  scope_.setSettings(scope_.settings());
  redraw();
}

void ServoMonitorPanel::addSamples(const std::vector<engine::CycleSample>& batch) {
  for (const auto& s : batch)
    if (s.flags & engine::kFeedbackOk) scope_.add(s.t, s.monitor);
  throttle_->request();  // 50 batches a second arrive; drawn at most 10 times, and only when shown
}

QString ServoMonitorPanel::channelName(int slot, int axis) const {
  const auto t = scope_.types()[static_cast<std::size_t>(slot)];
  return QStringLiteral("J%1 %2").arg(axis + 1).arg(QString::fromLatin1(link::melfa::dataTypeName(t)));
}

int ServoMonitorPanel::curveCount() const {
  throttle_->flush();
  return static_cast<int>(curves_.size());
}

void ServoMonitorPanel::redraw() {
  const auto& f = scope_.frame();
  const auto types = scope_.types();
  QString st;
  const auto& s = scope_.settings();
  if (scope_.frozen()) st = tr("frozen");
  else if (s.mode == ScopeMode::Roll) st = tr("rolling");
  else if (scope_.stopped()) st = tr("single shot captured (Re-arm for another)");
  else
    st = tr("armed: %1 on slot %2 J%3 %4 %5")
             .arg(edge_->currentText())
             .arg(s.triggerSlot + 1)
             .arg(s.triggerAxis + 1)
             .arg(s.edge == ScopeEdge::Rising ? QStringLiteral("↑") : QStringLiteral("↓"))
             .arg(s.level);
  st += tr(" · %1 triggers · %2 points").arg(scope_.triggers()).arg(f.size());
  state_->setText(st);
  if (scope_.frameSerial() == drawnSerial_) return;
  drawnSerial_ = scope_.frameSerial();
  // Slots in slot 1's unit go on the left axis, the others on the right.
  const QString leftUnit = QString::fromLatin1(link::monitorUnit(types[0] ? types[0] : monitorTypes()[0]));
  QString rightUnit;
  clearCurves(plot_);
  curves_.clear();
  std::vector<double> x(f.size()), y(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) x[i] = f[i].t;
  for (int k = 0; k < link::kMonitorSlots; ++k) {
    const QString unit = QString::fromLatin1(link::monitorUnit(types[static_cast<std::size_t>(k)]));
    const bool right = unit != leftUnit;
    for (int a = 0; a < axes_; ++a) {
      if (!show_[static_cast<std::size_t>(k)][static_cast<std::size_t>(a)]->isChecked()) continue;
      if (types[static_cast<std::size_t>(k)] == link::melfa::kNone) continue;
      for (std::size_t i = 0; i < f.size(); ++i) y[i] = f[i].v[static_cast<std::size_t>(k)][static_cast<std::size_t>(a)];
      if (right) rightUnit = unit;
      addCurve(plot_, channelName(k, a), x, y, axisColour(k, a), k == 1, right ? QwtPlot::yRight : QwtPlot::yLeft);
    }
  }
  for (auto* item : plot_->itemList(QwtPlotItem::Rtti_PlotCurve)) curves_.push_back(static_cast<QwtPlotCurve*>(item));
  plot_->setAxisTitle(QwtPlot::yLeft, leftUnit.isEmpty() ? tr("value") : QStringLiteral("[%1]").arg(leftUnit));
  plot_->enableAxis(QwtPlot::yRight, !rightUnit.isEmpty());
  if (!rightUnit.isEmpty()) plot_->setAxisTitle(QwtPlot::yRight, QStringLiteral("[%1]").arg(rightUnit));
  plot_->setAxisTitle(QwtPlot::xBottom, scope_.frameTriggered() ? tr("time from the trigger [s]") : tr("time [s]"));
  if (scope_.frameTriggered()) {
    triggerMarker_->setValue(0, s.level);
    triggerMarker_->setYAxis(QString::fromLatin1(link::monitorUnit(types[static_cast<std::size_t>(s.triggerSlot)])) == leftUnit
                                 ? QwtPlot::yLeft
                                 : QwtPlot::yRight);
    triggerMarker_->attach(plot_);
  } else {
    triggerMarker_->detach();
  }
  if (!f.empty()) plot_->setAxisScale(QwtPlot::xBottom, f.front().t, f.back().t);
  plot_->replot();
  updateCursorText();
}

void ServoMonitorPanel::setCursor(int which, double t) {
  if (which < 0 || which > 1) return;
  cursor_[static_cast<std::size_t>(which)]->setValue(t, 0);
  cursor_[static_cast<std::size_t>(which)]->attach(plot_);
  cursorSet_[static_cast<std::size_t>(which)] = true;
  plot_->replot();
  updateCursorText();
}

QString ServoMonitorPanel::cursorText() const { return cursorLabel_->text(); }

void ServoMonitorPanel::updateCursorText() {
  const auto& f = scope_.frame();
  if ((!cursorSet_[0] && !cursorSet_[1]) || f.empty()) return;
  auto nearest = [&](double t) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < f.size(); ++i)
      if (std::abs(f[i].t - t) < std::abs(f[best].t - t)) best = i;
    return best;
  };
  QStringList parts;
  std::array<std::size_t, 2> at{};
  for (int c = 0; c < 2; ++c) {
    if (!cursorSet_[static_cast<std::size_t>(c)]) continue;
    at[static_cast<std::size_t>(c)] = nearest(cursor_[static_cast<std::size_t>(c)]->xValue());
    QStringList vals;
    for (int k = 0; k < link::kMonitorSlots; ++k)
      for (int a = 0; a < axes_; ++a)
        if (show_[static_cast<std::size_t>(k)][static_cast<std::size_t>(a)]->isChecked() &&
            scope_.types()[static_cast<std::size_t>(k)])
          vals << QStringLiteral("%1 = %2").arg(
              channelName(k, a),
              withUnit(scope_.types()[static_cast<std::size_t>(k)], a,
                       f[at[static_cast<std::size_t>(c)]].v[static_cast<std::size_t>(k)][static_cast<std::size_t>(a)]));
    parts << tr("cursor %1 at %2 s: %3")
                 .arg(c + 1)
                 .arg(fixed(f[at[static_cast<std::size_t>(c)]].t, 4), vals.join(QStringLiteral(", ")));
  }
  if (cursorSet_[0] && cursorSet_[1]) {
    const double dt = f[at[1]].t - f[at[0]].t;
    parts << tr("Δt = %1 ms").arg(fixed(dt * 1e3, 2)) +
                 (std::abs(dt) > 1e-9 ? tr(" (%1 Hz)").arg(fixed(1.0 / std::abs(dt), 2)) : QString());
  }
  cursorLabel_->setText(parts.join(QStringLiteral("\n")));
}

bool ServoMonitorPanel::eventFilter(QObject* o, QEvent* e) {
  if (o == plot_->canvas() && e->type() == QEvent::MouseButtonPress) {
    auto* me = static_cast<QMouseEvent*>(e);
    const double t = plot_->invTransform(QwtPlot::xBottom, me->pos().x());
    setCursor(me->button() == Qt::RightButton ? 1 : 0, t);
    return true;
  }
  return QWidget::eventFilter(o, e);
}

bool ServoMonitorPanel::exportPlot(const QString& file) {
  throttle_->flush();
  return exportPlots({plot_}, {1.0}, file);
}

bool ServoMonitorPanel::exportCsv(const QString& file) const {
  QFile f(file);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Text)) return false;
  QTextStream out(&f);
  const auto types = scope_.types();
  out << (scope_.frameTriggered() ? "t_from_trigger_s" : "t_s");
  for (int k = 0; k < link::kMonitorSlots; ++k)
    for (int a = 0; a < axes_; ++a) {
      const QString unit = QString::fromLatin1(link::monitorUnit(types[static_cast<std::size_t>(k)]));
      out << ",slot" << k + 1 << "_J" << a + 1 << "_" << link::melfa::dataTypeName(types[static_cast<std::size_t>(k)])
          << (unit.isEmpty() ? QString()
                             : QStringLiteral("_") + QString(unit)
                                                         .replace(QStringLiteral(", "), QStringLiteral("_"))
                                                         .replace(QLatin1Char('%'), QStringLiteral("pct")));
    }
  out << "\n";
  out.setRealNumberPrecision(10);
  for (const auto& p : scope_.frame()) {
    out << p.t;
    for (int k = 0; k < link::kMonitorSlots; ++k)
      for (int a = 0; a < axes_; ++a) out << "," << p.v[static_cast<std::size_t>(k)][static_cast<std::size_t>(a)];
    out << "\n";
  }
  return true;
}

}  // namespace wb::widgets
