// SPDX-License-Identifier: Apache-2.0
#include "ReplayPanel.hpp"

#include <QCheckBox>
#include <QEvent>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <qwt_picker_machine.h>
#include <qwt_plot.h>
#include <qwt_plot_canvas.h>
#include <qwt_plot_curve.h>
#include <qwt_text.h>
#include <qwt_plot_marker.h>
#include <qwt_plot_picker.h>

#include "FileDialogs.hpp"
#include "PlotExport.hpp"
#include "PlotKit.hpp"
#include "RedrawThrottle.hpp"
#include "Units.hpp"
#include "WorkerTask.hpp"
#include "record/RecordingCut.hpp"

namespace wb::widgets {

namespace {
constexpr double kRad2Deg = 180.0 / M_PI;
const QColor kJointColours[] = {QColor(31, 119, 180), QColor(255, 127, 14), QColor(44, 160, 44),
                                QColor(214, 39, 40),  QColor(148, 103, 189), QColor(140, 86, 75),
                                QColor(227, 119, 194), QColor(127, 127, 127)};
QColor jointColour(std::size_t j) { return kJointColours[j % std::size(kJointColours)]; }
enum Plot { JointPlot = 0, ErrorPlot = 1, ToolPlot = 2, TimingPlot = 3 };

// Wrapped labels make a layout height-for-width, and the dock's scroll area then gives the
// panel its preferred height for the width (the plots pushed below the fold): the panel's
// outer layout answers no, so it takes the dock's height and the plots share it.
class PlainHeightLayout : public QVBoxLayout {
 public:
  using QVBoxLayout::QVBoxLayout;
  bool hasHeightForWidth() const override { return false; }
};
}  // namespace

ReplayPanel::ReplayPanel(QWidget* parent) : QWidget(parent) {
  auto* outer = new PlainHeightLayout(this);
  task_ = new WorkerTask(this);

  auto* files = new QHBoxLayout;
  open_ = new QPushButton(tr("Open recording..."));
  open_->setObjectName(QStringLiteral("replayOpen"));
  compare_ = new QPushButton(tr("Compare with..."));
  compare_->setObjectName(QStringLiteral("replayCompare"));
  compare_->setToolTip(tr("Lay a second recording over this one, with max and RMS tracking error per joint for both"));
  closeCompare_ = new QPushButton(tr("Close comparison"));
  exportCsv_ = new QPushButton(tr("Export span..."));
  exportCsv_->setToolTip(tr("The span the plots show as a recording of its own (CSV and sidecar)"));
  exportPlots_ = new QPushButton(tr("Export plots..."));
  for (auto* b : {open_, compare_, closeCompare_, exportCsv_, exportPlots_}) files->addWidget(b);
  files->addStretch(1);
  files->addWidget(new QLabel(tr("Joint:")));
  jointBox_ = new QComboBox;
  jointBox_->setObjectName(QStringLiteral("replayJoint"));
  jointBox_->addItem(tr("all"));
  jointBox_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  jointBox_->setMinimumContentsLength(7);
  files->addWidget(jointBox_);
  whole_ = new QPushButton(tr("Whole"));
  whole_->setToolTip(tr("Show the whole recording (drag a span on a plot to zoom all of them)"));
  files->addWidget(whole_);
  outer->addLayout(files);

  auto* transport = new QHBoxLayout;
  back_ = new QPushButton(QStringLiteral("◀|"));
  back_->setToolTip(tr("One cycle back"));
  play_ = new QPushButton(tr("Play"));
  play_->setObjectName(QStringLiteral("replayPlay"));
  play_->setCheckable(true);
  forward_ = new QPushButton(QStringLiteral("|▶"));
  forward_->setToolTip(tr("One cycle forward"));
  speedBox_ = new QComboBox;
  speedBox_->setObjectName(QStringLiteral("replaySpeed"));
  for (double s : {0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0}) speedBox_->addItem(QStringLiteral("×%1").arg(s), s);
  speedBox_->setCurrentIndex(3);
  speedBox_->setToolTip(tr("Playback speed relative to the recording's time"));
  scrub_ = new QSlider(Qt::Horizontal);
  scrub_->setObjectName(QStringLiteral("replayScrubber"));
  scrub_->setRange(0, 10000);
  timeLabel_ = new QLabel(tr("no recording"));
  timeLabel_->setMinimumWidth(170);
  live_ = new QPushButton(tr("Live view"));
  live_->setObjectName(QStringLiteral("replayLive"));
  live_->setToolTip(tr("The 3D view shows the arm as it is again"));
  for (QWidget* w : std::initializer_list<QWidget*>{back_, play_, forward_, speedBox_}) transport->addWidget(w);
  transport->addWidget(scrub_, 1);
  transport->addWidget(timeLabel_);
  transport->addWidget(live_);
  outer->addLayout(transport);

  // Left: what to show, the summary and the comparison; right: the plots.
  auto* body = new QHBoxLayout;
  auto* side = new QVBoxLayout;
  auto* chooseBox = new QWidget;
  chooseBox->setMaximumWidth(430);
  chooseBox->setLayout(side);
  auto* shows = new QGridLayout;
  const QString names[4] = {tr("Joint"), tr("Tracking error"), tr("Tool position"), tr("Cycle timing")};
  for (int k = 0; k < 4; ++k) {
    show_[k] = new QCheckBox(names[k]);
    show_[k]->setChecked(true);
    shows->addWidget(show_[k], k / 2, k % 2);
  }
  side->addLayout(shows);
  auto* form = new QHBoxLayout;
  alignRow_ = new QWidget;
  alignRow_->setLayout(form);
  form->setContentsMargins(0, 0, 0, 0);
  form->addWidget(new QLabel(tr("Align 2nd:")));
  alignBox_ = new QComboBox;
  alignBox_->addItems({tr("at the start"), tr("at the first stop")});
  shiftBox_ = new QDoubleSpinBox;
  shiftBox_->setRange(-86400, 86400);
  shiftBox_->setDecimals(3);
  shiftBox_->setSuffix(tr(" s"));
  shiftBox_->setToolTip(tr("Shift the second recording by hand, after the alignment"));
  form->addWidget(alignBox_);
  form->addWidget(shiftBox_);
  alignRow_->hide();  // with a second recording
  side->addWidget(alignRow_);

  summary_ = new QLabel;
  summary_->setObjectName(QStringLiteral("replaySummary"));
  summary_->setWordWrap(true);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  side->addWidget(summary_);
  message_ = new QLabel;
  message_->setObjectName(QStringLiteral("replayMessage"));
  message_->setWordWrap(true);

  side->addWidget(message_);

  table_ = new QTableWidget(0, 5);
  table_->setObjectName(QStringLiteral("replayComparison"));
  table_->setHorizontalHeaderLabels({tr("joint"), tr("max"), tr("RMS"), tr("2nd max"), tr("2nd RMS")});
  table_->setToolTip(tr("Tracking error q_ref − q per joint, max |e| and RMS [mrad]: the recording's, and the second one's when open"));
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setMinimumHeight(90);
  table_->verticalHeader()->setDefaultSectionSize(20);
  table_->hide();
  auto* caption = new QLabel(tr("Tracking error q_ref − q per joint [mrad]:"));
  side->addWidget(caption);
  side->addWidget(table_, 1);
  side->addStretch(0);
  body->addWidget(chooseBox);

  auto* grid = new QGridLayout;
  const QString yTitles[4] = {tr("joint [°]"), tr("q_ref − q [mrad]"), tr("tool [mm]"), tr("cycle [µs]")};
  for (int k = 0; k < 4; ++k) {
    // One time axis title per column, under the lower plots: the upper ones share it.
    plots_[k] = makePlot(this, QStringLiteral("replayPlot%1").arg(k), yTitles[k]);
    // Four plots in a dock: smaller axis titles, and the time title only under the lower two.
    for (const auto axis : {QwtPlot::yLeft, QwtPlot::xBottom}) {
      QwtText title = plots_[k]->axisTitle(axis);
      QFont font = title.font();
      font.setPointSizeF(font.pointSizeF() * 0.85);
      font.setBold(false);
      title.setFont(font);
      if (axis == QwtPlot::xBottom && k < 2) title = QwtText();
      plots_[k]->setAxisTitle(axis, title);
    }
    plots_[k]->setMinimumHeight(110);
    plots_[k]->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);  // may shrink below its hint
    cursor_[k] = new QwtPlotMarker;
    cursor_[k]->setLineStyle(QwtPlotMarker::VLine);
    cursor_[k]->setLinePen(QColor(106, 27, 154), 1.5);
    cursor_[k]->attach(plots_[k]);
    // Drag a span on any plot: all of them show it.
    auto* picker = new QwtPlotPicker(QwtPlot::xBottom, QwtPlot::yLeft, QwtPicker::RectRubberBand, QwtPicker::AlwaysOff,
                                     plots_[k]->canvas());
    picker->setStateMachine(new QwtPickerDragRectMachine);
    connect(picker, qOverload<const QRectF&>(&QwtPlotPicker::selected), this, [this](const QRectF& r) {
      if (r.width() > 0) setSpan(r.left(), r.right());
    });
    plots_[k]->canvas()->installEventFilter(this);
    grid->addWidget(plots_[k], k / 2, k % 2);
    connect(show_[k], &QCheckBox::toggled, plots_[k], &QWidget::setVisible);
  }
  body->addLayout(grid, 1);
  outer->addLayout(body, 1);

  redrawLater_ = new RedrawThrottle(this, [this] { redraw(); }, 60);
  cursorLater_ = new RedrawThrottle(this, [this] { moveCursor(); }, 40);

  connect(open_, &QPushButton::clicked, this, [this] {
    const QString p = openFileName(this, QStringLiteral("recording"), tr("Open recording"), tr("Recordings (*.csv);;All files (*)"));
    if (!p.isEmpty()) openFile(p);
  });
  connect(compare_, &QPushButton::clicked, this, [this] {
    const QString p = openFileName(this, QStringLiteral("recording"), tr("Compare with recording"),
                                   tr("Recordings (*.csv);;All files (*)"));
    if (!p.isEmpty()) openFile(p, true);
  });
  connect(closeCompare_, &QPushButton::clicked, this, &ReplayPanel::closeComparison);
  connect(exportCsv_, &QPushButton::clicked, this, [this] {
    const QString p = saveFileName(this, QStringLiteral("recording"), tr("Export span"),
                                   QFileInfo(QString::fromStdString(a_ ? a_->path : std::string())).completeBaseName() +
                                       QStringLiteral("-span.csv"),
                                   tr("CSV (*.csv)"));
    QString error;
    if (!p.isEmpty() && !exportSpan(p, error)) message_->setText(tr("Not exported: %1").arg(error));
  });
  connect(exportPlots_, &QPushButton::clicked, this, [this] {
    const QString p = saveFileName(this, QStringLiteral("plots"), tr("Export plots"), QStringLiteral("replay.png"),
                                   tr("PNG (*.png);;SVG (*.svg);;PDF (*.pdf)"));
    if (!p.isEmpty() && !exportPlots(p)) message_->setText(tr("Not exported: %1 cannot be written").arg(p));
  });
  connect(play_, &QPushButton::toggled, this, &ReplayPanel::setPlaying);
  connect(back_, &QPushButton::clicked, this, [this] { stepCycles(-1); });
  connect(forward_, &QPushButton::clicked, this, [this] { stepCycles(1); });
  connect(speedBox_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int i) { speed_ = speedBox_->itemData(i).toDouble(); });
  connect(scrub_, &QSlider::valueChanged, this, [this](int v) {
    if (!a_) return;
    setTime(span0_ + (span1_ - span0_) * v / 10000.0);
  });
  connect(live_, &QPushButton::clicked, this, [this] {
    setPlaying(false);
    emit replayEnded();
  });
  connect(whole_, &QPushButton::clicked, this, [this] { setSpan(startTime(), endTime()); });
  connect(jointBox_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { redrawLater_->request(); });
  connect(alignBox_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int i) { setAlignment(i == 1, shiftBox_->value()); });
  connect(shiftBox_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this](double s) { setAlignment(alignBox_->currentIndex() == 1, s); });

  timer_.setInterval(30);
  connect(&timer_, &QTimer::timeout, this, [this] {
    const double dt = clock_.restart() * 1e-3 * speed_;
    const double next = time_ + dt;
    setTime(std::min(next, span1_));
    if (next >= span1_) setPlaying(false);  // once to the end of the span shown, then it rests there
  });
  for (QWidget* w : std::initializer_list<QWidget*>{compare_, closeCompare_, exportCsv_, exportPlots_, play_, back_, forward_,
                                                    scrub_, live_, whole_})
    w->setEnabled(false);
  summary_->setText(tr("Open a recording: the workbench's own (Jog → Record..., `workbench-cli run --record`) or "
                       "any CSV of numbers with a t_s column (the experiments' --csv)."));
}

ReplayPanel::~ReplayPanel() = default;

bool ReplayPanel::busy() const { return task_->running(); }

ReplayPanel::Columns ReplayPanel::columnsOf(const record::Recording& r) {
  Columns c;
  c.t = r.column("t_s");
  for (int j = 1;; ++j) {
    const auto* q = r.column("q" + std::to_string(j) + "_rad");
    if (!q) break;
    c.q.push_back(q);
    c.qRef.push_back(r.column("q_ref" + std::to_string(j) + "_rad"));
    c.qCmd.push_back(r.column("q_cmd" + std::to_string(j) + "_rad"));
  }
  c.x = r.column("x_m");
  c.y = r.column("y_m");
  c.z = r.column("z_m");
  c.wake = r.column("wake_latency_us");
  c.compute = r.column("compute_us");
  return c;
}

bool ReplayPanel::openFile(const QString& path, bool compare) {
  if (busy() || (compare && !a_)) return false;
  loadingPath_ = path;
  loadingCompare_ = compare;
  message_->setText(tr("Reading %1...").arg(path));
  open_->setEnabled(false);
  compare_->setEnabled(false);
  const std::string p = path.toStdString();
  auto result = std::make_shared<std::shared_ptr<const record::Recording>>();
  task_->start(
      [p, result] {
        auto r = std::make_shared<record::Recording>(record::loadRecording(p));
        if (!r->column("t_s")) throw record::RecordingError(p, "", "no t_s column: not a recording of a run in time");
        if (r->rows() == 0) throw record::RecordingError(p, "", "no rows with numbers");
        // The replay looks rows up by time: t_s must not run backwards (runs appended to one file).
        const auto& t = *r->column("t_s");
        for (std::size_t i = 1; i < t.size(); ++i)
          if (t[i] < t[i - 1])
            throw record::RecordingError(p, "t_s", "runs backwards at data row " + std::to_string(i + 1) + " (" +
                                                       std::to_string(t[i]) + " s after " + std::to_string(t[i - 1]) +
                                                       " s): not one run");
        *result = std::move(r);
      },
      [this, result](const QString& error) {
        loading_ = *result;
        finishOpen(error);
      });
  return true;
}

void ReplayPanel::finishOpen(const QString& error) {
  open_->setEnabled(true);
  compare_->setEnabled(a_ != nullptr || (loading_ && !loadingCompare_));
  if (!error.isEmpty() || !loading_) {
    message_->setText(tr("Not opened: %1").arg(error));
    emit opened(false, error);
    return;
  }
  QStringList notes;
  for (const auto& n : loading_->notes) notes << QString::fromStdString(n);
  if (loading_->badRows > 0)
    notes << tr("%1 malformed row(s) left out, the first: %2")
                 .arg(loading_->badRows)
                 .arg(QString::fromStdString(loading_->describe(loading_->problems.front())));
  if (loadingCompare_) {
    b_ = std::move(loading_);
    cb_ = columnsOf(*b_);
    sb_ = record::summarize(*b_);
    stopsB_ = record::stopEvents(*b_);
    closeCompare_->setEnabled(true);
    alignRow_->show();
  } else {
    setPlaying(false);
    a_ = std::move(loading_);
    ca_ = columnsOf(*a_);
    sa_ = record::summarize(*a_);
    stopsA_ = record::stopEvents(*a_);
    {
      const QSignalBlocker block(jointBox_);
      jointBox_->clear();
      jointBox_->addItem(tr("all"));
      for (std::size_t j = 0; j < ca_.q.size(); ++j) jointBox_->addItem(tr("joint %1").arg(j + 1));
      jointBox_->setCurrentIndex(ca_.q.empty() ? 0 : 1);
    }
    span0_ = startTime();
    span1_ = endTime();
    time_ = span0_;
    for (QWidget* w : std::initializer_list<QWidget*>{compare_, exportCsv_, exportPlots_, play_, back_, forward_, scrub_, live_,
                                                      whole_})
      w->setEnabled(true);
  }
  loading_.reset();
  message_->setText(notes.join(QStringLiteral(" ")));
  showSummary();
  redraw();
  moveCursor();
  // (The 3D view is offered the recording when the cursor moves, not by opening it.)
  timeLabel_->setText(tr("t = %1 s of %2 s").arg(fixed(0.0, 3), fixed(endTime() - startTime(), 3)));
  emit opened(true, QString());
}

void ReplayPanel::closeComparison() {
  b_.reset();
  cb_ = Columns{};
  stopsB_.clear();
  closeCompare_->setEnabled(false);
  alignRow_->hide();
  showSummary();
  redrawLater_->request();
}

double ReplayPanel::startTime() const { return ca_.t && !ca_.t->empty() ? ca_.t->front() : 0; }
double ReplayPanel::endTime() const { return ca_.t && !ca_.t->empty() ? ca_.t->back() : 0; }

void ReplayPanel::setTime(double t) {
  if (!a_) return;
  time_ = std::clamp(t, startTime(), endTime());
  {
    const QSignalBlocker block(scrub_);
    const double share = span1_ > span0_ ? (time_ - span0_) / (span1_ - span0_) : 0;
    scrub_->setValue(static_cast<int>(std::lround(std::clamp(share, 0.0, 1.0) * 10000)));
  }
  cursorLater_->request();
  emitPose();
}

void ReplayPanel::stepCycles(int n) {
  if (!a_) return;
  setPlaying(false);
  const auto& t = *ca_.t;
  const auto row = static_cast<long long>(record::rowAt(t, time_ + 1e-12));
  const auto next = std::clamp<long long>(row + n, 0, static_cast<long long>(t.size()) - 1);
  setTime(t[static_cast<std::size_t>(next)]);
}

void ReplayPanel::setPlaying(bool on) {
  if (on && (!a_ || time_ >= span1_)) {
    if (!a_) on = false;
    else time_ = span0_;  // at the end: from the start of the span again
  }
  if (play_->isChecked() != on) {
    const QSignalBlocker block(play_);
    play_->setChecked(on);
  }
  play_->setText(on ? tr("Pause") : tr("Play"));
  if (on) {
    clock_.start();
    timer_.start();
  } else {
    timer_.stop();
  }
}

void ReplayPanel::setSpeed(double factor) {
  int best = 0;
  for (int i = 0; i < speedBox_->count(); ++i)
    if (std::abs(speedBox_->itemData(i).toDouble() - factor) < std::abs(speedBox_->itemData(best).toDouble() - factor)) best = i;
  speedBox_->setCurrentIndex(best);
}

void ReplayPanel::setSpan(double t0, double t1) {
  if (!a_) return;
  span0_ = std::max(startTime(), std::min(t0, t1));
  span1_ = std::min(endTime(), std::max(t0, t1));
  if (span1_ <= span0_) span1_ = std::min(endTime(), span0_ + 1e-3);
  if (time_ < span0_ || time_ > span1_) time_ = span0_;
  redraw();
  setTime(time_);
}

void ReplayPanel::setJoint(int joint) { jointBox_->setCurrentIndex(std::clamp(joint, 0, jointBox_->count() - 1)); }

void ReplayPanel::setAlignment(bool atFirstStop, double shift) {
  alignAtStop_ = atFirstStop;
  manualShift_ = shift;
  if (alignBox_->currentIndex() != (atFirstStop ? 1 : 0)) {
    const QSignalBlocker block(alignBox_);
    alignBox_->setCurrentIndex(atFirstStop ? 1 : 0);
  }
  if (shiftBox_->value() != shift) {
    const QSignalBlocker block(shiftBox_);
    shiftBox_->setValue(shift);
  }
  redrawLater_->request();
  cursorLater_->request();
}

double ReplayPanel::comparisonShift() const {
  if (!a_ || !b_ || !cb_.t || cb_.t->empty()) return 0;
  double shift = startTime() - cb_.t->front();
  if (alignAtStop_ && !stopsA_.empty() && !stopsB_.empty()) shift = stopsA_.front().t - stopsB_.front().t;
  return shift + manualShift_;
}

void ReplayPanel::redraw() {
  for (QwtPlot* p : plots_) clearCurves(p);
  for (auto* m : stopMarkers_) {
    m->detach();
    delete m;
  }
  stopMarkers_.clear();
  if (!a_) {
    for (QwtPlot* p : plots_) p->replot();
    return;
  }
  const int joint = jointBox_->currentIndex();  // 0: all
  const double shift = comparisonShift();
  std::vector<double> xt, xy;
  // One series of either recording, at two points per pixel column of the span.
  auto series = [&](QwtPlot* plot, const Columns& c, double sh, const QString& title, const QColor& colour, bool dashed,
                    auto value) {
    if (!c.t) return;
    const int columns = std::max(100, plot->canvas()->width());
    record::minMaxPerColumn(*c.t, span0_ - sh, span1_ - sh, columns, value, xt, xy);
    for (double& v : xt) v += sh;
    addCurve(plot, title, xt, xy, colour, dashed);
  };
  auto draw = [&](const Columns& c, double sh, bool second) {
    const QString tag = second ? tr(" (second)") : QString();
    for (std::size_t j = 0; j < c.q.size(); ++j) {
      if (joint != 0 && static_cast<int>(j) + 1 != joint) continue;
      const QColor col = jointColour(j);
      const auto* q = c.q[j];
      const auto* r = c.qRef[j];
      series(plots_[JointPlot], c, sh, tr("q%1").arg(j + 1) + tag, col, second, [q](std::size_t i) { return (*q)[i] * kRad2Deg; });
      if (r && joint != 0 && !second)
        series(plots_[JointPlot], c, sh, tr("q_ref%1").arg(j + 1), col.darker(160), true,
               [r](std::size_t i) { return (*r)[i] * kRad2Deg; });
      if (r)
        series(plots_[ErrorPlot], c, sh, tr("e%1").arg(j + 1) + tag, col, second,
               [q, r](std::size_t i) { return ((*r)[i] - (*q)[i]) * 1e3; });
    }
    const std::vector<double>* tool[] = {c.x, c.y, c.z};
    const char* axis[] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      if (tool[k]) {
        const auto* v = tool[k];
        series(plots_[ToolPlot], c, sh, QString::fromLatin1(axis[k]) + tag, jointColour(static_cast<std::size_t>(k)), second,
               [v](std::size_t i) { return (*v)[i] * 1e3; });
      }
    if (c.wake) {
      const auto* v = c.wake;
      series(plots_[TimingPlot], c, sh, tr("wake latency") + tag, QColor(31, 119, 180), second, [v](std::size_t i) { return (*v)[i]; });
    }
    if (c.compute) {
      const auto* v = c.compute;
      series(plots_[TimingPlot], c, sh, tr("compute") + tag, QColor(214, 39, 40), second, [v](std::size_t i) { return (*v)[i]; });
    }
  };
  draw(ca_, 0, false);
  if (b_) draw(cb_, shift, true);
  // The stops as markers on every plot (the first few dozen).
  auto markStops = [&](const std::vector<record::StopEvent>& stops, double sh, const QColor& colour) {
    int shown = 0;
    for (const auto& s : stops) {
      if (s.t + sh < span0_ || s.t + sh > span1_ || ++shown > 40) continue;
      for (QwtPlot* p : plots_) {
        auto* m = new QwtPlotMarker;
        m->setLineStyle(QwtPlotMarker::VLine);
        m->setLinePen(colour, 1.0, Qt::DashLine);
        m->setXValue(s.t + sh);
        m->setLabel(QwtText(QString::fromStdString(s.name)));
        m->setLabelAlignment(Qt::AlignRight | Qt::AlignTop);
        m->attach(p);
        stopMarkers_.push_back(m);
      }
    }
  };
  markStops(stopsA_, 0, QColor(198, 40, 40));
  if (b_) markStops(stopsB_, shift, QColor(230, 120, 120));
  for (QwtPlot* p : plots_) {
    p->setAxisScale(QwtPlot::xBottom, span0_, span1_);
    p->setAxisAutoScale(QwtPlot::yLeft);
    p->replot();
  }
}

int ReplayPanel::pointsDrawn(int plot) const {
  int n = 0;
  for (const QwtPlotItem* item : plots_[plot]->itemList(QwtPlotItem::Rtti_PlotCurve))
    n += static_cast<int>(static_cast<const QwtPlotCurve*>(item)->dataSize());
  return n;
}

void ReplayPanel::moveCursor() {
  for (int k = 0; k < 4; ++k) {
    cursor_[k]->setXValue(time_);
    plots_[k]->replot();
  }
}

void ReplayPanel::emitPose() {
  if (!a_) return;
  timeLabel_->setText(tr("t = %1 s of %2 s").arg(fixed(time_ - startTime(), 3), fixed(endTime() - startTime(), 3)));
  if (ca_.q.empty()) return;
  const std::size_t row = record::rowAt(*ca_.t, time_ + 1e-12);
  QVector<double> q, cmd;
  for (std::size_t j = 0; j < ca_.q.size(); ++j) {
    q.push_back((*ca_.q[j])[row]);
    cmd.push_back(ca_.qCmd[j] ? (*ca_.qCmd[j])[row] : q.back());
  }
  const QString name = QFileInfo(QString::fromStdString(a_->path)).fileName();
  const bool commanded = !ca_.qCmd.empty() && ca_.qCmd.front();
  emit replayPose(q, cmd,
                  (commanded ? tr("REPLAY %1 — t = %2 s — the arm shown is the recording, the ghost its command")
                             : tr("REPLAY %1 — t = %2 s — the arm shown is the recording"))
                      .arg(name, fixed(time_ - startTime(), 3)));
}

void ReplayPanel::showSummary() {
  if (!a_) return;
  auto describe = [](const record::Recording& r, const record::RecordingSummary& s) {
    QString text = tr("<b>%1</b>: %2 on %3, %4 ms, %5 s, %6 cycles, %7 dropped%8")
                       .arg(QFileInfo(QString::fromStdString(r.path)).fileName().toHtmlEscaped(),
                            QString::fromStdString(s.robot.empty() ? "?" : s.robot).toHtmlEscaped(),
                            QString::fromStdString(s.link.empty() ? "?" : s.link).toHtmlEscaped(), fixed(s.period * 1e3, 3),
                            fixed(s.duration, 3))
                       .arg(s.cycles)
                       .arg(s.samplesDropped)
                       .arg(s.stopReason.empty() || s.stopReason == "none"
                                ? QString()
                                : tr(", stopped: %1").arg(QString::fromStdString(s.stopReason).toHtmlEscaped()));
    if (s.wakeLatency.count > 0)
      text += tr("; wake p50/p99/max %1/%2/%3 µs, compute p99 %4 µs")
                  .arg(fixed(s.wakeLatency.p50 * 1e6, 1), fixed(s.wakeLatency.p99 * 1e6, 1), fixed(s.wakeLatency.max * 1e6, 1),
                       fixed(s.compute.p99 * 1e6, 1));
    return text;
  };
  QString text = describe(*a_, sa_);
  if (b_) text += QStringLiteral("<br>") + tr("2nd: ") + describe(*b_, sb_);
  summary_->setText(text);
  showTable();
}

// Max and RMS tracking error per joint: the first recording's, and the second's beside it.
void ReplayPanel::showTable() {
  if (!a_) return;
  const std::size_t n = std::max(sa_.maxTrackingError.size(), b_ ? sb_.maxTrackingError.size() : 0);
  table_->setRowCount(static_cast<int>(n));
  table_->setColumnHidden(3, !b_);
  table_->setColumnHidden(4, !b_);
  auto cell = [](const std::vector<double>& v, std::size_t j) {
    return j < v.size() ? fixed(v[j] * 1e3, 3) : QStringLiteral("—");
  };
  for (std::size_t j = 0; j < n; ++j) {
    const int r = static_cast<int>(j);
    const QStringList cells{QString::number(j + 1), cell(sa_.maxTrackingError, j), cell(sa_.rmsTrackingError, j),
                            b_ ? cell(sb_.maxTrackingError, j) : QString(), b_ ? cell(sb_.rmsTrackingError, j) : QString()};
    for (int k = 0; k < cells.size(); ++k) table_->setItem(r, k, new QTableWidgetItem(cells[k]));
  }
  table_->setVisible(n > 0);
  if (n == 0 && b_) message_->setText(tr("Neither recording has q and q_ref columns: no tracking error to compare."));
}

bool ReplayPanel::exportSpan(const QString& file, QString& error) {
  if (!a_) {
    error = tr("no recording open");
    return false;
  }
  try {
    const auto cut = record::cutRecording(a_->path, span0_, span1_, file.toStdString());
    message_->setText(tr("Exported %1 rows (%2 s) to %3 and its sidecar").arg(cut.rows).arg(fixed(cut.duration, 3), file));
    return true;
  } catch (const std::exception& e) {
    error = QString::fromStdString(e.what());
    return false;
  }
}

bool ReplayPanel::exportPlots(const QString& file) {
  std::vector<QwtPlot*> shown;
  std::vector<double> widths;
  for (int k = 0; k < 4; ++k)
    if (show_[k]->isChecked()) shown.push_back(plots_[k]), widths.push_back(1.0);
  return !shown.empty() && widgets::exportPlots(shown, widths, file, true);
}

double ReplayPanel::cursorOn(int plot) {
  cursorLater_->flush();
  return cursor_[plot]->xValue();
}

QList<QwtPlot*> ReplayPanel::plots() const { return {plots_[0], plots_[1], plots_[2], plots_[3]}; }
QString ReplayPanel::summaryText() const { return summary_->text(); }
QString ReplayPanel::message() const { return message_->text(); }

bool ReplayPanel::eventFilter(QObject* watched, QEvent* e) {
  if (e->type() == QEvent::Resize && a_) redrawLater_->request();  // a canvas's pixel columns changed
  return QWidget::eventFilter(watched, e);
}

}  // namespace wb::widgets
