// SPDX-License-Identifier: Apache-2.0
#include "ControllerExplorerPanel.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QTextStream>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <qwt_legend.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_grid.h>

#include "PlotExport.hpp"
#include "PlotKit.hpp"
#include "RangeGuard.hpp"
#include "Units.hpp"
#include "control/Gains.hpp"
#include "model/RobotLoader.hpp"

#include "FileDialogs.hpp"
#include "WorkerTask.hpp"

namespace wb::widgets {

namespace {

/// Spheres as (x, y, z, radius) for the 3D view and the window.
QVector<QVector4D> toVec4(const std::vector<nmpc::Sphere>& list) {
  QVector<QVector4D> v;
  for (const auto& s : list)
    v.push_back(QVector4D(static_cast<float>(s.centre.x()), static_cast<float>(s.centre.y()), static_cast<float>(s.centre.z()),
                          static_cast<float>(s.radius)));
  return v;
}
}  // namespace

ControllerExplorerPanel::ControllerExplorerPanel(QWidget* parent) : QWidget(parent) {
  auto* outer = new QHBoxLayout(this);
  auto* side = new QVBoxLayout;
  auto* form = new QFormLayout;
  robot_ = new QComboBox(this);
  robot_->setObjectName(QStringLiteral("explorerRobot"));
  for (const auto& r : model::listRobots()) robot_->addItem(QString::fromStdString(r));
  robot_->setCurrentText(QStringLiteral("puma560"));
  controller_ = new QComboBox(this);
  controller_->setObjectName(QStringLiteral("explorerController"));
  for (const auto& c : study::controllerNames()) controller_->addItem(QString::fromStdString(c));
  bandwidth_ = new QDoubleSpinBox(this);
  bandwidth_->setObjectName(QStringLiteral("explorerBandwidth"));
  bandwidth_->setRange(0.5, 500);
  bandwidth_->setValue(25);
  bandwidth_->setSuffix(tr(" rad/s"));
  bandwidth_->setToolTip(tr("Closed-loop natural frequency wn: kp = wn² m, kd = 2 wn m per joint (ζ = 1)"));
  periodMs_ = new QDoubleSpinBox(this);
  periodMs_->setObjectName(QStringLiteral("explorerPeriod"));
  periodMs_->setRange(0.1, 20);
  periodMs_->setDecimals(2);
  periodMs_->setValue(1.0);
  periodMs_->setSuffix(tr(" ms"));
  horizon_ = new QComboBox(this);
  horizon_->setObjectName(QStringLiteral("explorerHorizon"));
  horizon_->addItem(tr("20 ms in 5 ms steps"), QStringLiteral("20ms"));
  horizon_->addItem(tr("90 ms in 30 ms steps"), QStringLiteral("90ms"));
  horizon_->addItem(tr("100 ms in 5 ms steps (MPC)"), QStringLiteral("100ms"));
  joint_ = new QSpinBox(this);
  joint_->setRange(1, 6);
  joint_->setPrefix(tr("joint "));
  form->addRow(tr("Robot"), robot_);
  form->addRow(tr("Controller"), controller_);
  form->addRow(tr("Bandwidth"), bandwidth_);
  form->addRow(tr("Control period"), periodMs_);
  form->addRow(tr("NMPC horizon"), horizon_);
  form->addRow(tr("Plot"), joint_);
  side->addLayout(form);
  hint_ = new QLabel(this);
  hint_->setObjectName(QStringLiteral("explorerHint"));
  hint_->setWordWrap(true);
  side->addWidget(hint_);

  auto* obstacles = new QGroupBox(tr("NMPC spheres (base frame, m)"), this);
  auto* ol = new QVBoxLayout(obstacles);
  spheres_ = new QTableWidget(0, 4, obstacles);
  spheres_->setObjectName(QStringLiteral("explorerSpheres"));
  spheres_->setHorizontalHeaderLabels({tr("x"), tr("y"), tr("z"), tr("radius")});
  spheres_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  spheres_->verticalHeader()->setDefaultSectionSize(22);
  spheres_->setMinimumHeight(90);
  obstacles->setMinimumHeight(150);
  ol->addWidget(spheres_);
  auto* sphereButtons = new QHBoxLayout;
  auto* add = new QPushButton(tr("Add"), obstacles);
  auto* remove = new QPushButton(tr("Remove"), obstacles);
  sphereButtons->addWidget(add);
  sphereButtons->addWidget(remove);
  ol->addLayout(sphereButtons);
  side->addWidget(obstacles);

  run_ = new QPushButton(tr("Run (virtual time)"), this);
  run_->setObjectName(QStringLiteral("explorerRun"));
  cancel_ = new QPushButton(tr("Cancel"), this);
  cancel_->setEnabled(false);
  auto* runRow = new QHBoxLayout;
  runRow->addWidget(run_);
  runRow->addWidget(cancel_);
  side->addLayout(runRow);
  live_ = new QPushButton(tr("Run NMPC live on the engine"), this);
  live_->setObjectName(QStringLiteral("explorerLive"));
  live_->setToolTip(
      tr("The NMPC as the engine's controller on the connected arm: a sweep from where it stands, "
         "budget 15 % of the period"));
  side->addWidget(live_);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 100);
  progress_->setValue(0);
  side->addWidget(progress_);
  message_ = new QLabel(tr("Choose a controller and run the joint sweep."), this);
  message_->setObjectName(QStringLiteral("explorerMessage"));
  message_->setWordWrap(true);
  side->addWidget(message_);
  RangeGuard::attach(bandwidth_, tr("Bandwidth"), message_);
  RangeGuard::attach(periodMs_, tr("Control period"), message_);
  RangeGuard::attach(joint_, tr("Plot"), message_);
  auto* exportRow = new QHBoxLayout;
  auto* png = new QPushButton(tr("Export plots..."), this);
  auto* csv = new QPushButton(tr("Export CSV..."), this);
  exportRow->addWidget(png);
  exportRow->addWidget(csv);
  side->addLayout(exportRow);
  side->addStretch(1);
  auto* sideWidget = new QWidget;
  sideWidget->setLayout(side);
  sideWidget->setMaximumWidth(350);
  auto* scroll = new QScrollArea(this);  // the form keeps its height; a short dock scrolls it
  scroll->setWidget(sideWidget);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  scroll->setFixedWidth(370);
  outer->addWidget(scroll);

  auto* grid = new QGridLayout;
  qPlot_ = makePlot(this, QStringLiteral("explorerJointPlot"), tr("joint [°]"));
  errPlot_ = makePlot(this, QStringLiteral("explorerErrorPlot"), tr("max |e| [°]"));
  tauPlot_ = makePlot(this, QStringLiteral("explorerTorquePlot"), tr("torque [N m]"));
  stepPlot_ = makePlot(this, QStringLiteral("explorerStepPlot"), tr("step time [µs]"));
  errPlot_->enableAxis(QwtPlot::yRight);
  errPlot_->setAxisTitle(QwtPlot::yRight, tr("NMPC cost (penalty) [-]"));
  stepPlot_->enableAxis(QwtPlot::yRight);
  stepPlot_->setAxisTitle(QwtPlot::yRight, tr("clearance [m]"));
  grid->addWidget(qPlot_, 0, 0);
  grid->addWidget(errPlot_, 0, 1);
  grid->addWidget(tauPlot_, 1, 0);
  grid->addWidget(stepPlot_, 1, 1);
  outer->addLayout(grid, 1);

  task_ = new WorkerTask(this);
  connect(task_, &WorkerTask::progressed, this, [this](double share) { progress_->setValue(static_cast<int>(100 * share)); });
  connect(run_, &QPushButton::clicked, this, [this] { run(); });
  connect(cancel_, &QPushButton::clicked, this, &ControllerExplorerPanel::cancel);
  connect(add, &QPushButton::clicked, this, [this] { addSphere(0.4, 0.0, 0.4, 0.05); });
  connect(remove, &QPushButton::clicked, this, [this] {
    const int r = spheres_->currentRow();
    spheres_->removeRow(r >= 0 ? r : spheres_->rowCount() - 1);
    publishSpheres();
  });
  connect(spheres_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem*) { publishSpheres(); });
  connect(live_, &QPushButton::clicked, this, [this] {
    QString err;
    const auto list = spheres(&err);
    if (!err.isEmpty()) {
      message_->setText(tr("Not run: %1").arg(err));
      return;
    }
    const QVector<QVector4D> v = toVec4(list);
    const QString c = controller_->currentText();
    const QString solver = c.startsWith(QLatin1String("nmpc-")) ? c.mid(5) : QStringLiteral("powell");
    message_->setText(tr("NMPC (%1) handed to the engine; watch the arm, the Jog and the Jitter panels.").arg(solver));
    emit runLiveRequested(solver, horizon_->currentData().toString(), v);
  });
  connect(joint_, qOverload<int>(&QSpinBox::valueChanged), this, [this](int) { redraw(); });
  connect(controller_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int) {
    // The full-horizon MPC plans over its own 20 steps of 5 ms unless the user picks another;
    // the held-target NMPC goes back to its 20 ms (predicting 100 ms is slow for it).
    const bool ddp = controller_->currentText() == QLatin1String("nmpc-ddp");
    if (ddp) horizon_->setCurrentIndex(horizon_->findData(QStringLiteral("100ms")));
    else if (horizon_->currentData().toString() == QLatin1String("100ms"))
      horizon_->setCurrentIndex(horizon_->findData(QStringLiteral("20ms")));
  });
  for (auto* c : {robot_, controller_, horizon_})
    connect(c, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int) { updateHint(); });
  connect(bandwidth_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double) { updateHint(); });
  connect(periodMs_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double) { updateHint(); });
  connect(png, &QPushButton::clicked, this, [this] {
    const QString f = saveFileName(this, QStringLiteral("export"), tr("Export plots"), QStringLiteral("controller.png"),
                                   tr("Images (*.png *.svg *.pdf)"));
    if (!f.isEmpty() && !exportPlot(f)) message_->setText(tr("Could not write %1 (png, svg or pdf)").arg(f));
  });
  connect(csv, &QPushButton::clicked, this, [this] {
    const QString f = saveFileName(this, QStringLiteral("export"), tr("Export data"), QStringLiteral("controller.csv"),
                                   tr("CSV (*.csv)"));
    if (!f.isEmpty() && !exportCsv(f)) message_->setText(tr("Could not write %1 (is there a run?)").arg(f));
  });
  updateHint();
}

// The task (a child) cancels and joins its run before the panel's members go.
ControllerExplorerPanel::~ControllerExplorerPanel() { delete task_; }

void ControllerExplorerPanel::setRobot(const QString& name) { robot_->setCurrentText(name); }
void ControllerExplorerPanel::setController(const QString& name) { controller_->setCurrentText(name); }
void ControllerExplorerPanel::setBandwidth(double wn) { bandwidth_->setValue(wn); }
void ControllerExplorerPanel::setPeriodMs(double ms) { periodMs_->setValue(ms); }
void ControllerExplorerPanel::setHorizon(const QString& preset) {
  const int i = horizon_->findData(preset);
  if (i >= 0) horizon_->setCurrentIndex(i);
}

void ControllerExplorerPanel::addSphere(double x, double y, double z, double radius) {
  const int r = spheres_->rowCount();
  const QSignalBlocker quiet(spheres_);  // one update for the whole row
  spheres_->insertRow(r);
  const double v[] = {x, y, z, radius};
  for (int c = 0; c < 4; ++c) spheres_->setItem(r, c, new QTableWidgetItem(QString::number(v[c])));
  publishSpheres();
}

session::ExplorerSetup ControllerExplorerPanel::setup() const {
  session::ExplorerSetup s;
  s.controller = controller_->currentText().toStdString();
  s.horizon = horizon_->currentData().toString().toStdString();
  s.bandwidth = bandwidth_->value();
  s.periodMs = periodMs_->value();
  for (const auto& sp : spheres()) s.spheres.push_back({sp.centre.x(), sp.centre.y(), sp.centre.z(), sp.radius});
  return s;
}

QStringList ControllerExplorerPanel::applySetup(const session::ExplorerSetup& s) {
  QStringList problems;
  const QString c = QString::fromStdString(s.controller);
  if (controller_->findText(c) >= 0) controller_->setCurrentText(c);
  else problems << tr("the controller '%1' is not one the explorer knows").arg(c);
  const int h = horizon_->findData(QString::fromStdString(s.horizon));
  if (h >= 0) horizon_->setCurrentIndex(h);
  else if (!s.horizon.empty()) problems << tr("the NMPC horizon '%1' is not 20ms, 90ms or 100ms").arg(QString::fromStdString(s.horizon));
  auto setIn = [&](QDoubleSpinBox* box, double v, const QString& what, const QString& unit) {
    if (v >= box->minimum() && v <= box->maximum()) box->setValue(v);
    else problems << tr("the %1 %2 %3 is outside %4–%5 %3").arg(what).arg(v).arg(unit).arg(box->minimum()).arg(box->maximum());
  };
  setIn(bandwidth_, s.bandwidth, tr("bandwidth"), QStringLiteral("rad/s"));
  setIn(periodMs_, s.periodMs, tr("period"), QStringLiteral("ms"));
  {
    const QSignalBlocker quiet(spheres_);
    spheres_->setRowCount(0);
  }
  for (const auto& sp : s.spheres) addSphere(sp.x, sp.y, sp.z, sp.r);
  publishSpheres();
  return problems;
}

void ControllerExplorerPanel::publishSpheres() {
  QString err;
  const auto list = spheres(&err);
  if (!err.isEmpty()) return;  // keep the last valid picture until the cell is fixed
  emit spheresChanged(toVec4(list));
}

void ControllerExplorerPanel::setLiveAvailable(bool on, const QString& why) {
  liveAvailable_ = on;
  liveWhy_ = why;
  updateHint();
}

std::vector<nmpc::Sphere> ControllerExplorerPanel::spheres(QString* error) const {
  static const char* fields[] = {"x", "y", "z", "radius"};
  std::vector<nmpc::Sphere> out;
  for (int r = 0; r < spheres_->rowCount(); ++r) {
    double v[4];
    for (int c = 0; c < 4; ++c) {
      const auto* item = spheres_->item(r, c);
      bool ok = false;
      v[c] = item ? item->text().toDouble(&ok) : 0.0;
      if (!ok || !std::isfinite(v[c]) || (c == 3 && v[c] <= 0)) {
        if (error)
          *error = tr("sphere %1: %2 must be %3")
                       .arg(r + 1)
                       .arg(QLatin1String(fields[c]))
                       .arg(c == 3 ? tr("a number > 0 (m)") : tr("a number (m)"));
        return {};
      }
    }
    out.push_back({Eigen::Vector3d(v[0], v[1], v[2]), v[3]});
  }
  return out;
}

QString ControllerExplorerPanel::message() const { return message_->text(); }
QString ControllerExplorerPanel::stabilityHint() const { return hint_->text(); }

void ControllerExplorerPanel::updateHint() {
  const QString c = controller_->currentText();
  const double wn = bandwidth_->value(), dt = periodMs_->value() * 1e-3;
  QString h;
  const bool nmpc = c.startsWith(QLatin1String("nmpc"));
  horizon_->setEnabled(nmpc);
  spheres_->setEnabled(nmpc);
  live_->setEnabled(nmpc && liveAvailable_);
  live_->setToolTip(!nmpc                ? tr("Only the NMPC runs live on the engine")
                    : liveAvailable_     ? tr("The NMPC as the engine's controller on the connected arm: a sweep from "
                                                  "where it stands, budget 15 % of the period")
                    : liveWhy_.isEmpty() ? tr("Connect the engine first (Jog dock)")
                                         : liveWhy_);
  bandwidth_->setEnabled(!nmpc);
  if (c == QLatin1String("nmpc-ddp")) {
    h = tr("Full-horizon MPC: one torque per joint for every step of the horizon (live on the RV-2F: servo targets), "
           "solved by DDP (iLQR, Gauss–Newton, line search), warm-started by shifting. Cost: tracking + velocity + effort + "
           "velocity limits + spheres. The plot shows its cost, the summary its iterations per cycle; live, the 3D view "
           "draws its planned tool path (magenta).");
  } else if (nmpc) {
    h = tr("NMPC sets a PD+ loop's target; cost: horizon error + velocity term + spheres. %1.")
            .arg(c == QLatin1String("nmpc-lm") ? tr("Levenberg–Marquardt, warm-started") : tr("Powell, appendix D settings"));
  } else {
    h = tr("kp = wn² m, kd = 2 wn m per joint (critically damped).");
    if (c.contains(QLatin1String("pid"))) h += tr(" ki = kp wn / 5: Routh–Hurwitz kd kp > m ki holds (2 wn³ m² > wn³ m² / 5).");
    const double wdt = wn * dt;
    h += tr(" wn·dt = %1").arg(wdt, 0, 'f', 3);
    h += wdt > 0.3 ? tr(" — too coarse: the sampled loop may ring or go unstable; lower wn or the period.")
                   : tr(" — the sampled loop is well inside its stable range.");
  }
  hint_->setText(h);
  hint_->setStyleSheet(!nmpc && wn * dt > 0.3 ? QStringLiteral("color: #b71c1c") : QString());
}

bool ControllerExplorerPanel::run() {
  if (task_->running()) {
    message_->setText(tr("A run is in progress; cancel it first."));
    return false;
  }
  QString err;
  study::ControllerRunRequest req;
  req.spheres = spheres(&err);
  if (!err.isEmpty()) {
    message_->setText(tr("Not run: %1").arg(err));
    return false;
  }
  req.robot = robot_->currentText().toStdString();
  req.controller = controller_->currentText().toStdString();
  req.bandwidth = bandwidth_->value();
  req.dt = periodMs_->value() * 1e-3;
  const QString preset = horizon_->currentData().toString();
  if (!nmpc::Horizon::parsePreset(preset.toStdString(), req.horizon)) {
    message_->setText(tr("Not run: '%1' is not a horizon preset").arg(preset));
    return false;
  }
  req.cancel = task_->cancelFlag();
  req.progress = task_->progress();
  pending_.reset();
  task_->start([this, req] { pending_ = study::runController(req); }, [this](const QString& error) { finish(error); });
  run_->setEnabled(false);
  cancel_->setEnabled(true);
  message_->setText(tr("Running %1 on %2...").arg(controller_->currentText(), robot_->currentText()));
  return true;
}

void ControllerExplorerPanel::cancel() { task_->cancel(); }
bool ControllerExplorerPanel::isRunning() const { return task_->running(); }

void ControllerExplorerPanel::finish(const QString& error) {
  run_->setEnabled(true);
  cancel_->setEnabled(false);
  bool ok = false;
  if (!error.isEmpty()) {
    message_->setText(tr("Not run: %1").arg(error));
  } else if (pending_ && pending_->result.cancelled) {
    message_->setText(tr("Cancelled; the plots keep the last complete run."));
  } else if (pending_) {
    if (last_) previous_ = std::move(last_);
    last_ = std::move(*pending_);
    const auto& r = last_->result;
    const double k = angleScale(*last_);
    auto angle = [k](double v) { return k == 1 ? fixed(v, 4) + tr(" rad|m") : fixed(v * k, 3) + QStringLiteral("°"); };
    QString m = tr("%1 on %2 (%3): ")
                    .arg(QString::fromStdString(last_->controller), QString::fromStdString(last_->robot),
                         QString::fromStdString(last_->plant));
    if (r.diverged) {
      // No final error: there is no end state to speak of, only when it blew up.
      m += tr("diverged at t = %1 s: the loop is unstable (max error before that %2); the plots stop there, clipped.")
               .arg(fixed(r.divergedAt, 3), angle(r.maxError));
    } else {
      m += tr("max error %1, RMS %2, final %3, RMS torque %4 N m")
               .arg(angle(r.maxError), angle(r.rmsError), angle(r.finalError), fixed(r.rmsTorque, 2));
      if (!last_->clearance.empty())
        m += tr(", least clearance %1").arg(mm(*std::min_element(last_->clearance.begin(), last_->clearance.end())));
      if (!r.healthy) m += tr(" — the plant failed (unstable loop)");
    }
    if (last_->iterationsMax > 0)
      m += tr("; solver iterations per cycle: mean %1, max %2").arg(fixed(last_->iterationsMean, 2)).arg(last_->iterationsMax);
    message_->setText(m);
    progress_->setValue(100);
    ok = true;
    joint_->setMaximum(static_cast<int>(last_->start.size()));
    redraw();
  }
  pending_.reset();
  emit runFinished(ok);
}

double ControllerExplorerPanel::angleScale(const study::ControllerRun& run) const {
  try {
    const model::RobotModel m = model::loadRobot(run.robot);
    for (const auto& j : m.joints)
      if (j.type != model::JointType::Revolute) return 1.0;
    return 180.0 / M_PI;
  } catch (const std::exception&) {
    return 1.0;
  }
}

void ControllerExplorerPanel::redraw() {
  for (auto* p : plots()) clearCurves(p);
  const int j = joint_->value() - 1;
  // What a diverged run may draw: beyond these no arm goes (joint 720°, error 360°, 10 kN m),
  // and the painter stays clear of 1e+33.
  constexpr double kJointBound = 4 * M_PI, kErrorBound = 2 * M_PI, kTorqueBound = 1e4, kCostBound = 1e6;
  const bool anyHealthy = (last_ && !last_->result.diverged) || (previous_ && !previous_->result.diverged);
  auto draw = [&](const study::ControllerRun& run, bool dashed) {
    const auto& r = run.result;
    if (j >= run.start.size()) return;
    const double k = angleScale(run);
    const QString tag = dashed ? tr(" (previous: %1)").arg(QString::fromStdString(run.controller)) : QString();
    std::vector<double> q, qr, e, tau, step, cost = run.cost;
    for (std::size_t i = 0; i < r.t.size(); ++i) {
      q.push_back(r.q[i][j]);
      qr.push_back(r.qRef[i][j]);
      e.push_back((r.qRef[i] - r.q[i]).cwiseAbs().maxCoeff());
      tau.push_back(r.tau[i][j]);
    }
    if (r.diverged) {
      auto clip = [](std::vector<double>& v, double bound) {
        for (double& x : v) x = std::isfinite(x) ? std::clamp(x, -bound, bound) : bound;
      };
      clip(q, kJointBound);
      clip(e, kErrorBound);
      clip(tau, kTorqueBound);
      clip(cost, kCostBound);
    }
    for (auto* v : {&q, &qr, &e})
      for (double& x : *v) x *= k;
    for (double s : run.stepSeconds) step.push_back(s * 1e6);
    const QColor main = dashed ? QColor(120, 120, 120) : QColor(21, 101, 192);
    std::vector<QwtPlotCurve*> added;
    added.push_back(addCurve(qPlot_, tr("q") + tag, r.t, q, main, dashed));
    if (!dashed) addCurve(qPlot_, tr("reference"), r.t, qr, QColor(0, 0, 0), true);
    added.push_back(addCurve(errPlot_, tr("error") + tag, r.t, e, dashed ? main : QColor(198, 40, 40), dashed));
    added.push_back(addCurve(tauPlot_, tr("torque") + tag, r.t, tau, dashed ? main : QColor(46, 125, 50), dashed));
    addCurve(stepPlot_, tr("step time") + tag, r.t, step, dashed ? main : QColor(239, 108, 0), dashed);
    if (!cost.empty())
      added.push_back(
          addCurve(errPlot_, tr("NMPC cost") + tag, r.t, cost, dashed ? main : QColor(0, 121, 107), dashed, QwtPlot::yRight));
    if (!run.clearance.empty())
      addCurve(stepPlot_, tr("clearance") + tag, r.t, run.clearance, dashed ? main : QColor(106, 27, 154), dashed,
               QwtPlot::yRight);
    // A diverged run does not set the scales while a sound run is there to read.
    if (r.diverged && anyHealthy)
      for (auto* c : added) c->setItemAttribute(QwtPlotItem::AutoScale, false);
  };
  if (previous_) draw(*previous_, true);
  if (last_) draw(*last_, false);
  const bool degrees = (last_ ? angleScale(*last_) : 1.0) != 1.0;
  qPlot_->setAxisTitle(QwtPlot::yLeft, degrees ? tr("joint [°]") : tr("joint [rad | m]"));
  errPlot_->setAxisTitle(QwtPlot::yLeft, degrees ? tr("max |e| [°]") : tr("max |e| [rad | m]"));
  qPlot_->setTitle(tr("joint %1 and its reference").arg(j + 1));
  for (auto* p : plots()) p->replot();
}

bool ControllerExplorerPanel::exportPlot(const QString& file) { return exportPlots(plots(), {1, 1, 1, 1}, file, true); }

bool ControllerExplorerPanel::exportCsv(const QString& file) const {
  if (!last_) return false;
  QFile f(file);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Text)) return false;
  QTextStream out(&f);
  out.setRealNumberPrecision(10);
  const auto& r = last_->result;
  const int n = static_cast<int>(last_->start.size());
  out << "t_s";
  for (int i = 1; i <= n; ++i) out << ",q" << i << "_rad";
  for (int i = 1; i <= n; ++i) out << ",q_ref" << i << "_rad";
  for (int i = 1; i <= n; ++i) out << ",tau" << i << "_nm";
  out << ",step_us";
  if (!last_->clearance.empty()) out << ",clearance_m";
  out << "\n";
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    out << r.t[k];
    for (int i = 0; i < n; ++i) out << "," << r.q[k][i];
    for (int i = 0; i < n; ++i) out << "," << r.qRef[k][i];
    for (int i = 0; i < n; ++i) out << "," << r.tau[k][i];
    out << "," << (k < last_->stepSeconds.size() ? last_->stepSeconds[k] * 1e6 : 0.0);
    if (!last_->clearance.empty()) out << "," << last_->clearance[k];
    out << "\n";
  }
  return true;
}

}  // namespace wb::widgets
