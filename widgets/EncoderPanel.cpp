// SPDX-License-Identifier: Apache-2.0
#include "EncoderPanel.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>
#include <fstream>
#include <qwt_plot.h>

#include "PlotKit.hpp"
#include "encoder/Capture.hpp"

#include "FileDialogs.hpp"
#include "Units.hpp"

namespace wb::widgets {

namespace {
enum Col { kId, kCount, kAbsolute, kAngle, kRate, kController, kDiff, kGood, kBadCheck, kBadFrame, kSkipped, kTimedOut, kCols };
constexpr double kDeg = 180.0 / M_PI;
const QColor kAxisColours[8] = {QColor(21, 101, 192), QColor(239, 108, 0), QColor(46, 125, 50), QColor(198, 40, 40),
                                QColor(106, 27, 154), QColor(0, 131, 143), QColor(93, 64, 55),  QColor(120, 120, 120)};
}  // namespace

EncoderPanel::EncoderPanel(QWidget* parent) : QWidget(parent), monitor_(std::make_unique<encoder::EncoderMonitor>()) {
  auto* outer = new QVBoxLayout(this);
  auto* row = new QHBoxLayout;
  kind_ = new QComboBox(this);
  kind_->setObjectName(QStringLiteral("encoderSource"));
  kind_->addItem(tr("demo capture (generated)"), QStringLiteral("demo"));
  kind_->addItem(tr("replay a capture file"), QStringLiteral("replay"));
  kind_->addItem(tr("serial ports (live)"), QStringLiteral("serial"));
  what_ = new QLineEdit(this);
  what_->setObjectName(QStringLiteral("encoderWhat"));
  auto* browse = new QPushButton(tr("…"), this);
  browse->setToolTip(tr("Choose a capture file"));
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString f = openFileName(this, QStringLiteral("capture"), tr("Encoder capture"),
                                   tr("Captures (*.txt *.cap);;All files (*)"));
    if (!f.isEmpty()) {
      what_->setText(f);
      kind_->setCurrentIndex(1);
    }
  });
  auto placeholder = [this] {
    const QString k = kind_->currentData().toString();
    what_->setPlaceholderText(k == QLatin1String("serial")   ? tr("/dev/ttyUSB0,/dev/ttyUSB1,… (one bus per axis, 2.5 Mbit/s)")
                              : k == QLatin1String("replay") ? tr("capture file (workbench-cli encoder generate writes one)")
                                                             : tr("no input needed: 6 axes with garbage, drops and corruption"));
  };
  connect(kind_, qOverload<int>(&QComboBox::currentIndexChanged), this, placeholder);
  placeholder();
  speed_ = new QDoubleSpinBox(this);
  speed_->setRange(0.01, 100);
  speed_->setValue(1);
  speed_->setPrefix(tr("×"));
  speed_->setToolTip(tr("Replay speed"));
  loop_ = new QCheckBox(tr("loop"), this);
  loop_->setObjectName(QStringLiteral("encoderLoop"));
  loop_->setChecked(true);
  start_ = new QPushButton(tr("Start"), this);
  start_->setObjectName(QStringLiteral("encoderStart"));
  connect(start_, &QPushButton::clicked, this, [this] {
    if (running()) return stopSource();
    QString err;
    startSource(kind_->currentData().toString(), what_->text(), err);
  });
  align_ = new QPushButton(tr("Align to controller"), this);
  align_->setToolTip(tr("Offset each encoder angle so that it reads the controller's joint now"));
  connect(align_, &QPushButton::clicked, this, &EncoderPanel::alignToController);
  row->addWidget(kind_);
  row->addWidget(what_, 1);
  row->addWidget(browse);
  row->addWidget(speed_);
  row->addWidget(loop_);
  row->addWidget(start_);
  row->addWidget(align_);
  outer->addLayout(row);

  auto* body = new QHBoxLayout;
  table_ = new QTableWidget(6, kCols, this);
  table_->setObjectName(QStringLiteral("encoderTable"));
  table_->setHorizontalHeaderLabels({tr("ID"), tr("IC"), tr("counts"), tr("angle [°]"), tr("rate [°/s]"), tr("controller [°]"),
                                     tr("diff [°]"), tr("frames"), tr("bad check"), tr("bad frame"), tr("skipped B"),
                                     tr("timed out")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->verticalHeader()->setDefaultSectionSize(21);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  body->addWidget(table_, 3);
  plot_ = makePlot(this, QStringLiteral("encoderPlot"), tr("joint angle [°]"));
  body->addWidget(plot_, 2);
  outer->addLayout(body, 1);
  scaleNote_ = new QLabel(this);
  scaleNote_->setWordWrap(true);
  outer->addWidget(scaleNote_);
  status_ = new QLabel(tr("stopped"), this);
  status_->setObjectName(QStringLiteral("encoderStatus"));
  status_->setWordWrap(true);
  outer->addWidget(status_);
  timer_ = new QTimer(this);
  timer_->setInterval(20);
  connect(timer_, &QTimer::timeout, this, &EncoderPanel::poll);
}

EncoderPanel::~EncoderPanel() { monitor_->stop(); }

void EncoderPanel::setRobot(const model::RobotModel& m) {
  stopSource();
  scales_ = encoder::scalesOf(m);
  dof_ = m.dof();
  gear_.clear();
  for (const auto& j : m.joints) gear_.push_back(j.motor ? j.motor->gearRatio : 1.0);
  bool assumed = false;
  for (const auto& s : scales_) assumed = assumed || s.assumed;
  scaleNote_->setText(
      assumed ? tr("Angles: %1 gives no encoder resolution, so one wrap of the 26-bit count (2²⁶) is taken as one "
                   "motor turn, through each axis's gear ratio (1 without motor data). Give `encoder.counts_per_turn` "
                   "in the robot file for true angles.")
                    .arg(QString::fromStdString(m.name))
              : tr("Angles through the robot file's encoder resolution and gear ratios."));
  offset_.fill(0);
  haveSample_ = false;
}

bool EncoderPanel::startSource(const QString& kind, const QString& what, QString& error) {
  stopSource();
  encoder::MonitorSource src;
  try {
    if (kind == QLatin1String("serial")) {
      src.kind = encoder::MonitorSource::Kind::Serial;
      for (const QString& d : what.split(QLatin1Char(','), Qt::SkipEmptyParts)) src.devices.push_back(d.trimmed().toStdString());
      if (src.devices.empty()) throw std::runtime_error("name the serial devices, one per axis");
    } else if (kind == QLatin1String("replay")) {
      std::ifstream in(what.toStdString());
      if (!in) throw std::runtime_error(what.toStdString() + ": cannot be read");
      src.capture = encoder::readCapture(in, what.toStdString());
      int axes = 1;
      for (const auto& t : src.capture) axes = std::max(axes, t.axis);
      src.axes = std::min(axes, encoder::kMaxAxes);
    } else if (kind == QLatin1String("demo")) {
      encoder::GeneratorOptions g;
      g.axes = std::clamp(dof_, 1, encoder::kMaxAxes);
      g.duration = 10;
      g.garbageRate = 0.01;
      g.dropRate = 0.005;
      g.corruptRate = 0.005;
      g.silenceRate = 0.005;
      src.capture = encoder::generateCapture(g).transfers;
      src.axes = g.axes;
    } else {
      throw std::runtime_error("unknown source '" + kind.toStdString() + "' (demo, replay or serial)");
    }
  } catch (const std::exception& e) {
    error = QString::fromStdString(e.what());
    status_->setText(tr("not started: %1").arg(error));
    return false;
  }
  src.speed = speed_->value();
  src.loop = loop_->isChecked();
  std::string err;
  if (!monitor_->start(std::move(src), scales_, err)) {
    error = QString::fromStdString(err);
    status_->setText(tr("not started: %1").arg(error));
    return false;
  }
  histT_.assign(encoder::kMaxAxes, {});
  histA_.assign(encoder::kMaxAxes, {});
  snap_ = {};
  start_->setText(tr("Stop"));
  status_->setText(tr("reading…"));
  timer_->start();
  return true;
}

void EncoderPanel::stopSource() {
  monitor_->stop();
  if (timer_) timer_->stop();
  if (start_) start_->setText(tr("Start"));
  poll();
}

bool EncoderPanel::running() const { return monitor_->running() && snap_.running; }

void EncoderPanel::addSamples(const std::vector<engine::CycleSample>& batch) {
  for (auto it = batch.rbegin(); it != batch.rend(); ++it)
    if (it->flags & engine::kFeedbackOk) {
      lastSample_ = *it;
      haveSample_ = true;
      break;
    }
}

void EncoderPanel::alignToController() {
  if (!haveSample_) {
    status_->setText(tr("Align: no controller feedback (connect the engine first)"));
    return;
  }
  for (int i = 0; i < snap_.axes && i < lastSample_.dof; ++i)
    offset_[static_cast<std::size_t>(i)] = lastSample_.q[static_cast<std::size_t>(i)] -
                                           snap_.axis[static_cast<std::size_t>(i)].angle;
  refresh();
}

double EncoderPanel::difference(int i) const {
  if (!haveSample_ || i < 0 || i >= snap_.axes || i >= lastSample_.dof || !snap_.axis[static_cast<std::size_t>(i)].valid)
    return std::nan("");
  return snap_.axis[static_cast<std::size_t>(i)].angle + offset_[static_cast<std::size_t>(i)] -
         lastSample_.q[static_cast<std::size_t>(i)];
}

void EncoderPanel::poll() {
  encoder::Snapshot s;
  if (!monitor_->snapshots().read(s)) return;
  snap_ = s;
  for (int i = 0; i < s.axes; ++i) {
    const auto& a = s.axis[static_cast<std::size_t>(i)];
    if (!a.valid) continue;
    auto& t = histT_[static_cast<std::size_t>(i)];
    auto& y = histA_[static_cast<std::size_t>(i)];
    if (!t.empty() && a.time < t.back()) t.clear(), y.clear();  // a looped replay starts again
    t.push_back(a.time);
    y.push_back((a.angle + offset_[static_cast<std::size_t>(i)]) * kDeg);
    const double keep = a.time - 10.0;
    std::size_t drop = 0;
    while (drop < t.size() && t[drop] < keep) ++drop;
    if (drop) t.erase(t.begin(), t.begin() + static_cast<long>(drop)), y.erase(y.begin(), y.begin() + static_cast<long>(drop));
  }
  refresh();
}

QString EncoderPanel::statusText() const { return status_->text(); }

void EncoderPanel::refresh() {
  const auto& s = snap_;
  table_->setRowCount(s.axes);
  auto set = [&](int r, int c, const QString& text) {
    auto* it = table_->item(r, c);
    if (!it) table_->setItem(r, c, it = new QTableWidgetItem);
    it->setText(text);
    it->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  };
  for (int i = 0; i < s.axes; ++i) {
    const auto& a = s.axis[static_cast<std::size_t>(i)];
    table_->setVerticalHeaderItem(i, new QTableWidgetItem(QStringLiteral("J%1").arg(i + 1)));
    set(i, kId, a.haveId ? QStringLiteral("0x%1").arg(a.id, 4, 16, QLatin1Char('0')) : QStringLiteral("–"));
    set(i, kCount, a.valid ? QString::number(a.count) : QStringLiteral("–"));
    set(i, kAbsolute, a.valid ? QString::number(a.absolute) : QStringLiteral("–"));
    set(i, kAngle, a.valid ? fixed((a.angle + offset_[static_cast<std::size_t>(i)]) * kDeg, 3) : QStringLiteral("–"));
    set(i, kRate, a.valid ? fixed(a.rate * kDeg, 2) : QStringLiteral("–"));
    const bool ctrl = haveSample_ && i < lastSample_.dof;
    set(i, kController, ctrl ? fixed(lastSample_.q[static_cast<std::size_t>(i)] * kDeg, 3) : QStringLiteral("–"));
    const double d = difference(i);
    set(i, kDiff, std::isnan(d) ? QStringLiteral("–") : fixed(d * kDeg, 3));
    set(i, kGood, QString::number(a.counters.good));
    set(i, kBadCheck, QString::number(a.counters.badChecksum));
    set(i, kBadFrame, QString::number(a.counters.badFrame));
    set(i, kSkipped, QString::number(a.counters.skippedBytes));
    set(i, kTimedOut, QString::number(a.counters.timedOut));
  }
  clearCurves(plot_);
  for (int i = 0; i < s.axes && i < static_cast<int>(histT_.size()); ++i)
    addCurve(plot_, QStringLiteral("J%1").arg(i + 1), histT_[static_cast<std::size_t>(i)], histA_[static_cast<std::size_t>(i)],
             kAxisColours[i % 8], false);
  plot_->replot();
  std::uint64_t good = 0, bad = 0, lost = 0;
  for (int i = 0; i < s.axes; ++i) {
    good += s.axis[static_cast<std::size_t>(i)].counters.good;
    bad += s.axis[static_cast<std::size_t>(i)].counters.badChecksum + s.axis[static_cast<std::size_t>(i)].counters.badFrame;
    lost += s.axis[static_cast<std::size_t>(i)].counters.timedOut;
  }
  QString st = s.error[0]            ? tr("stopped: %1").arg(QString::fromLatin1(s.error))
               : s.finished          ? tr("replay finished")
               : monitor_->running() ? tr("reading")
                                     : tr("stopped");
  if (s.axes > 0) st += tr(" · %1 s · %2 frames, %3 refused, %4 timed out").arg(fixed(s.time, 2)).arg(good).arg(bad).arg(lost);
  status_->setText(st);
}

}  // namespace wb::widgets
