// SPDX-License-Identifier: Apache-2.0
#include "IdentificationPanel.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QStackedWidget>
#include <QTabWidget>
#include <QTableWidget>
#include <QTextStream>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_scale_engine.h>

#include "PlotKit.hpp"
#include "RangeGuard.hpp"
#include "Units.hpp"
#include "ident/Estimation.hpp"
#include "ident/Excitation.hpp"
#include "ident/Polynomial.hpp"
#include "model/RobotLoader.hpp"

#include "FileDialogs.hpp"

namespace wb::widgets {

namespace {
std::vector<double> toStd(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
QStringList csvHeader(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly | QIODevice::Text)) return {};
  QStringList cols = QTextStream(&f).readLine().split(QLatin1Char(','));
  for (auto& c : cols) c = c.trimmed();
  return cols;
}
}  // namespace

IdentificationPanel::IdentificationPanel(QWidget* parent) : QWidget(parent) {
  auto* root = new QHBoxLayout(this);
  auto* side = new QVBoxLayout;
  root->addLayout(side, 0);

  // Data.
  auto* dataBox = new QGroupBox(tr("Data"));
  auto* dataLayout = new QVBoxLayout(dataBox);
  source_ = new QComboBox;
  source_->setObjectName(QStringLiteral("identSource"));
  source_->addItems({tr("Excite the simulated robot"), tr("Open CSV files")});
  dataLayout->addWidget(source_);
  sourceStack_ = new QStackedWidget;
  auto* excitePage = new QWidget;
  auto* ef = new QFormLayout(excitePage);
  ef->setContentsMargins(0, 0, 0, 0);
  axis_ = new QSpinBox;
  axis_->setObjectName(QStringLiteral("identAxis"));
  axis_->setRange(1, 6);
  axis_->setValue(2);
  signal_ = new QComboBox;
  signal_->setObjectName(QStringLiteral("identSignal"));
  signal_->addItems({QStringLiteral("prbs"), QStringLiteral("square"), QStringLiteral("step"), QStringLiteral("chirp")});
  amplitude_ = new QDoubleSpinBox;
  amplitude_->setObjectName(QStringLiteral("identAmplitude"));
  amplitude_->setRange(0.005, 1.5);
  amplitude_->setDecimals(3);
  amplitude_->setSingleStep(0.01);
  amplitude_->setValue(0.1);
  amplitude_->setSuffix(tr(" rad"));
  duration_ = new QDoubleSpinBox;
  duration_->setRange(1, 120);
  duration_->setValue(8);
  duration_->setSuffix(tr(" s"));
  periodMs_ = new QDoubleSpinBox;
  periodMs_->setObjectName(QStringLiteral("identPeriod"));
  periodMs_->setRange(0.5, 20);
  periodMs_->setDecimals(2);
  periodMs_->setValue(3.5);
  periodMs_->setSuffix(tr(" ms"));
  excite_ = new QPushButton(tr("Run excitation"));
  excite_->setObjectName(QStringLiteral("identExcite"));
  excite_->setToolTip(tr("The axis with its controller, from the ready pose; validation: a square wave of 1.5x the amplitude"));
  ef->addRow(tr("Axis"), axis_);
  ef->addRow(tr("Signal"), signal_);
  ef->addRow(tr("Amplitude"), amplitude_);
  ef->addRow(tr("Duration"), duration_);
  ef->addRow(tr("Period"), periodMs_);
  ef->addRow(excite_);
  sourceStack_->addWidget(excitePage);
  auto* filePage = new QWidget;
  auto* ff = new QFormLayout(filePage);
  ff->setContentsMargins(0, 0, 0, 0);
  file_ = new QLineEdit;
  file_->setObjectName(QStringLiteral("identFile"));
  auto* browse = new QPushButton(tr("Open..."));
  auto* fileRow = new QHBoxLayout;
  fileRow->addWidget(file_, 1);
  fileRow->addWidget(browse);
  validationFile_ = new QLineEdit;
  validationFile_->setPlaceholderText(tr("none: the data's last part"));
  timeCol_ = new QComboBox;
  inCol_ = new QComboBox;
  outCol_ = new QComboBox;
  for (auto* c : {timeCol_, inCol_, outCol_}) c->setEditable(true);
  split_ = new QDoubleSpinBox;
  split_->setRange(0.2, 0.9);
  split_->setSingleStep(0.05);
  split_->setValue(0.7);
  split_->setToolTip(tr("Training share of the data when no validation file is given"));
  auto* load = new QPushButton(tr("Load"));
  load->setObjectName(QStringLiteral("identLoad"));
  ff->addRow(tr("CSV"), fileRow);
  ff->addRow(tr("Validation CSV"), validationFile_);
  ff->addRow(tr("Time column"), timeCol_);
  ff->addRow(tr("Input column"), inCol_);
  ff->addRow(tr("Output column"), outCol_);
  ff->addRow(tr("Training share"), split_);
  ff->addRow(load);
  sourceStack_->addWidget(filePage);
  dataLayout->addWidget(sourceStack_);
  side->addWidget(dataBox);
  connect(source_, qOverload<int>(&QComboBox::currentIndexChanged), sourceStack_, &QStackedWidget::setCurrentIndex);
  connect(excite_, &QPushButton::clicked, this, &IdentificationPanel::runExcitation);
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString p = openFileName(this, QStringLiteral("ident-data"), tr("Identification data"), tr("CSV (*.csv);;All files (*)"));
    if (p.isEmpty()) return;
    file_->setText(p);
    const QStringList cols = csvHeader(p);
    for (auto* c : {timeCol_, inCol_, outCol_}) {
      c->clear();
      c->addItems(cols);
    }
    if (cols.size() > 2) {
      inCol_->setCurrentIndex(1);
      outCol_->setCurrentIndex(2);
    }
  });
  connect(load, &QPushButton::clicked, this, [this] {
    loadFiles(file_->text(), validationFile_->text(), timeCol_->currentText(), inCol_->currentText(), outCol_->currentText());
  });

  // Model.
  auto* modelBox = new QGroupBox(tr("Model"));
  auto* mf = new QFormLayout(modelBox);
  structure_ = new QComboBox;
  structure_->setObjectName(QStringLiteral("identStructure"));
  structure_->addItems({QStringLiteral("arx"), QStringLiteral("armax"), QStringLiteral("oe"), QStringLiteral("bj"), QStringLiteral("nn")});
  mf->addRow(tr("Structure"), structure_);
  auto spin = [](int lo, int hi, int v, const char* name) {
    auto* s = new QSpinBox;
    s->setRange(lo, hi);
    s->setValue(v);
    s->setObjectName(QString::fromLatin1(name));
    return s;
  };
  na_ = spin(0, 10, 2, "identNa");
  nb_ = spin(1, 10, 2, "identNb");
  nc_ = spin(0, 10, 1, "identNc");
  nd_ = spin(0, 10, 1, "identNd");
  nf_ = spin(0, 10, 2, "identNf");
  nk_ = spin(0, 10, 1, "identNk");
  auto* orders = new QHBoxLayout;
  for (auto [label, box] : std::vector<std::pair<const char*, QSpinBox*>>{{"na", na_}, {"nb", nb_}, {"nc", nc_}, {"nd", nd_}, {"nf", nf_}, {"nk", nk_}}) {
    orders->addWidget(new QLabel(QString::fromLatin1(label)));
    orders->addWidget(box);
  }
  mf->addRow(tr("Orders"), orders);
  hidden_ = new QLineEdit(QStringLiteral("32, 32"));
  hidden_->setToolTip(tr("Hidden layer sizes (ReLU); inputs: 5 past outputs and the previous and current input"));
  epochs_ = spin(1, 5000, 200, "identEpochs");
  mf->addRow(tr("NN hidden"), hidden_);
  mf->addRow(tr("NN epochs"), epochs_);
  auto* buttons = new QHBoxLayout;
  fit_ = new QPushButton(tr("Fit"));
  fit_->setObjectName(QStringLiteral("identFit"));
  cancel_ = new QPushButton(tr("Cancel"));
  cancel_->setObjectName(QStringLiteral("identCancel"));
  cancel_->setEnabled(false);
  scanButton_ = new QPushButton(tr("ARX order scan"));
  scanButton_->setObjectName(QStringLiteral("identScan"));
  scanButton_->setToolTip(tr("ARX for na 1..4, nb 1..4 at the chosen nk: AIC, FPE and validation fit"));
  buttons->addWidget(fit_);
  buttons->addWidget(cancel_);
  buttons->addWidget(scanButton_);
  mf->addRow(buttons);
  side->addWidget(modelBox);
  connect(structure_, &QComboBox::currentTextChanged, this, &IdentificationPanel::updateOrderFields);
  connect(fit_, &QPushButton::clicked, this, &IdentificationPanel::fit);
  connect(cancel_, &QPushButton::clicked, this, &IdentificationPanel::cancel);
  connect(scanButton_, &QPushButton::clicked, this, &IdentificationPanel::orderScan);

  progress_ = new QProgressBar;
  progress_->setRange(0, 100);
  side->addWidget(progress_);
  message_ = new QLabel(tr("Run an excitation or load a CSV, then fit."));
  message_->setObjectName(QStringLiteral("identMessage"));
  message_->setWordWrap(true);
  message_->setMinimumWidth(320);
  side->addWidget(message_);
  RangeGuard::attach(amplitude_, tr("Amplitude"), message_);
  RangeGuard::attach(duration_, tr("Duration"), message_);
  RangeGuard::attach(periodMs_, tr("Period"), message_);
  RangeGuard::attach(split_, tr("Training share"), message_);
  auto* actions = new QHBoxLayout;
  save_ = new QPushButton(tr("Save model..."));
  save_->setObjectName(QStringLiteral("identSave"));
  apply_ = new QPushButton(tr("Apply to simulated robot"));
  apply_->setObjectName(QStringLiteral("identApply"));
  apply_->setToolTip(tr("The simulated robot's axis answers as this model from the next connection (polynomial models)"));
  save_->setEnabled(false);
  apply_->setEnabled(false);
  actions->addWidget(save_);
  actions->addWidget(apply_);
  side->addLayout(actions);
  side->addStretch(1);
  connect(save_, &QPushButton::clicked, this, [this] {
    const QString p = saveFileName(this, QStringLiteral("model"), tr("Save model"), QStringLiteral("axis-model.json"), tr("JSON (*.json)"));
    if (!p.isEmpty()) saveModel(p);
  });
  connect(apply_, &QPushButton::clicked, this, [this] {
    if (!poly_) return;
    emit applyRequested(axis_->value(), QString::fromStdString(ident::toJson(*poly_).dump()));
  });

  // Results.
  auto* tabs = new QTabWidget;
  root->addWidget(tabs, 1);
  outPlot_ = makePlot(this, QStringLiteral("identOutputPlot"), tr("output [rad]"));
  corrPlot_ = makePlot(this, QStringLiteral("identCorrelationPlot"), tr("correlation"), tr("lag [samples]"));
  lossPlot_ = makePlot(this, QStringLiteral("identLossPlot"), tr("loss (normalised MSE)"), tr("epoch"));
  lossPlot_->setAxisScaleEngine(QwtPlot::yLeft, new QwtLogScaleEngine);
  tabs->addTab(outPlot_, tr("Measured vs model"));
  tabs->addTab(corrPlot_, tr("Residual correlations"));
  tabs->addTab(lossPlot_, tr("NN loss"));
  models_ = new QTableWidget(0, 6);
  models_->setObjectName(QStringLiteral("identModels"));
  models_->setHorizontalHeaderLabels({tr("model"), tr("orders"), tr("fit [%]"), tr("validation fit [%]"), tr("one-step [%]"),
                                      tr("residuals white")});
  models_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  models_->verticalHeader()->hide();
  models_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  tabs->addTab(models_, tr("Models"));
  scan_ = new QTableWidget(0, 6);
  scan_->setObjectName(QStringLiteral("identScanTable"));
  scan_->setHorizontalHeaderLabels({tr("na"), tr("nb"), tr("params"), tr("AIC"), tr("FPE"), tr("validation fit [%]")});
  scan_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  scan_->verticalHeader()->hide();
  scan_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  tabs->addTab(scan_, tr("Order scan"));
  tabs->setObjectName(QStringLiteral("identTabs"));

  poll_ = new QTimer(this);
  poll_->setInterval(100);
  connect(poll_, &QTimer::timeout, this, [this] { progress_->setValue(static_cast<int>(100 * progressValue_.load())); });
  updateOrderFields();
}

IdentificationPanel::~IdentificationPanel() {
  if (worker_) {
    cancelFlag_ = true;
    worker_->wait();
  }
}

QList<QwtPlot*> IdentificationPanel::plots() const { return {outPlot_, corrPlot_, lossPlot_}; }

void IdentificationPanel::setRobot(const QString& nameOrPath, int dof) {
  robot_ = nameOrPath;
  axis_->setMaximum(std::max(1, dof));
}

void IdentificationPanel::setStructure(const QString& name) { structure_->setCurrentText(name); }
void IdentificationPanel::setOrders(int na, int nb, int nc, int nd, int nf, int nk) {
  na_->setValue(na);
  nb_->setValue(nb);
  nc_->setValue(nc);
  nd_->setValue(nd);
  nf_->setValue(nf);
  nk_->setValue(nk);
}
void IdentificationPanel::setEpochs(int epochs) { epochs_->setValue(epochs); }

void IdentificationPanel::updateOrderFields() {
  const QString s = structure_->currentText();
  na_->setEnabled(s == QLatin1String("arx") || s == QLatin1String("armax"));
  nc_->setEnabled(s == QLatin1String("armax") || s == QLatin1String("bj"));
  nd_->setEnabled(s == QLatin1String("bj"));
  nf_->setEnabled(s == QLatin1String("oe") || s == QLatin1String("bj"));
  const bool poly = s != QLatin1String("nn");
  nb_->setEnabled(poly);
  nk_->setEnabled(poly);
  hidden_->setEnabled(!poly);
  epochs_->setEnabled(!poly);
}

std::optional<double> IdentificationPanel::validationFit() const {
  if (!poly_ && !nn_) return std::nullopt;
  return validation_.fitPercent;
}

bool IdentificationPanel::runExcitation() {
  if (busy()) return false;
  try {
    const model::RobotModel m = model::loadRobot(robot_.toStdString());
    ident::ExcitationOptions o;
    ident::parseSignal(signal_->currentText().toStdString(), o.signal);
    o.amplitude = amplitude_->value();
    o.duration = duration_->value();
    o.bitTime = std::max(0.05, 10 * periodMs_->value() * 1e-3);
    o.period = std::max(0.5, duration_->value() / 4);
    const double dt = periodMs_->value() * 1e-3;
    const ident::ExcitationRun train = ident::runExcitation(m, axis_->value(), o, dt);
    ident::ExcitationOptions v;  // another signal for an independent check
    v.signal = ident::Signal::Square;
    v.amplitude = 1.5 * o.amplitude;
    v.period = 1.0;
    v.duration = std::max(2.0, o.duration / 2);
    const ident::ExcitationRun check = ident::runExcitation(m, axis_->value(), v, dt);
    train_ = ident::detrend(train.data(), ident::Detrend::Mean, &u0_, &y0_);
    check_ = check.data();
    check_.u.array() -= u0_;
    check_.y.array() -= y0_;
    tTrain_ = train.t;
    tCheck_ = check.t;
    dataLabel_ = tr("%1 axis %2, %3 %4").arg(robot_).arg(axis_->value()).arg(signal_->currentText(), degrees(o.amplitude, 2));
    QString w;
    for (const auto& s : train.warnings) w += QStringLiteral(" ") + QString::fromStdString(s);
    message_->setText(tr("Excited %1: %2 training and %3 validation samples at %4 ms.%5")
                          .arg(dataLabel_)
                          .arg(train_.y.size())
                          .arg(check_.y.size())
                          .arg(fixed(periodMs_->value(), 2), w));
  } catch (const std::exception& e) {
    message_->setText(tr("Not excited: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  poly_.reset();
  nn_.reset();
  redraw();
  return true;
}

bool IdentificationPanel::loadFiles(const QString& data, const QString& validation, const QString& time, const QString& input,
                                    const QString& output) {
  if (busy()) return false;
  try {
    const ident::LoadedData d = ident::loadCsv(data.toStdString(), time.toStdString(), input.toStdString(), output.toStdString());
    ident::IdData train = d.data, check;
    std::vector<double> tt = d.t, tc;
    QStringList warnings;
    for (const auto& w : d.warnings) warnings << QString::fromStdString(w);
    if (validation.trimmed().isEmpty()) {
      std::tie(train, check) = ident::split(d.data, split_->value());
      tc.assign(d.t.begin() + train.y.size(), d.t.end());
      tt.resize(static_cast<std::size_t>(train.y.size()));
    } else {
      const ident::LoadedData v =
          ident::loadCsv(validation.trimmed().toStdString(), time.toStdString(), input.toStdString(), output.toStdString());
      for (const auto& w : v.warnings) warnings << QString::fromStdString(w);
      check = v.data;
      tc = v.t;
    }
    train_ = ident::detrend(train, ident::Detrend::Mean, &u0_, &y0_);
    check_ = check;
    check_.u.array() -= u0_;
    check_.y.array() -= y0_;
    tTrain_ = tt;
    tCheck_ = tc;
    dataLabel_ = QFileInfo(data).fileName();
    message_->setText(tr("Loaded %1: %2 training and %3 validation samples at %4 ms.%5")
                          .arg(dataLabel_)
                          .arg(train_.y.size())
                          .arg(check_.y.size())
                          .arg(fixed(train_.dt * 1e3, 3))
                          .arg(warnings.isEmpty() ? QString() : tr(" Warning: ") + warnings.join(QStringLiteral(" "))));
  } catch (const std::exception& e) {
    message_->setText(tr("Not loaded: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  poly_.reset();
  nn_.reset();
  redraw();
  return true;
}

bool IdentificationPanel::fit() {
  if (busy()) {
    message_->setText(tr("A fit is running; cancel it first."));
    return false;
  }
  if (!hasData()) {
    message_->setText(tr("No data: run an excitation or load a CSV first."));
    return false;
  }
  const QString s = structure_->currentText();
  cancelFlag_ = false;
  progressValue_ = 0;
  pendingPoly_.reset();
  pendingNn_.reset();
  pendingError_.clear();
  const ident::IdData train = train_, check = check_;
  if (s == QLatin1String("nn")) {
    ident::NeuralOptions o;
    o.epochs = epochs_->value();
    o.hidden.clear();
    for (const QString& h : hidden_->text().split(QLatin1Char(','), Qt::SkipEmptyParts)) {
      bool ok = false;
      const int n = h.trimmed().toInt(&ok);
      if (!ok || n < 1 || n > 512) {
        message_->setText(tr("Not fitted: hidden layer '%1' is not a size 1..512").arg(h.trimmed()));
        return false;
      }
      o.hidden.push_back(n);
    }
    o.cancel = &cancelFlag_;
    const int epochs = o.epochs;
    o.progress = [this, epochs](int epoch, double, double) { progressValue_ = static_cast<double>(epoch) / epochs; };
    worker_ = QThread::create([this, o, train, check] {
      try {
        pendingNn_ = ident::trainNeural(train, &check, o);
      } catch (const std::exception& e) {
        pendingError_ = QString::fromStdString(e.what());
      }
    });
  } else {
    ident::Structure st;
    ident::parseStructure(s.toStdString(), st);
    ident::Orders o;
    o.na = na_->value();
    o.nb = nb_->value();
    o.nc = nc_->value();
    o.nd = nd_->value();
    o.nf = nf_->value();
    o.nk = nk_->value();
    ident::PemOptions po;
    po.cancel = &cancelFlag_;
    po.progress = [this](int it, double) { progressValue_ = std::min(0.99, it / 30.0); };
    worker_ = QThread::create([this, st, o, po, train] {
      try {
        pendingPoly_ = ident::fitModel(train, st, o, po);
      } catch (const std::exception& e) {
        pendingError_ = QString::fromStdString(e.what());
      }
    });
  }
  connect(worker_, &QThread::finished, this, &IdentificationPanel::finish);
  fit_->setEnabled(false);
  scanButton_->setEnabled(false);
  cancel_->setEnabled(true);
  message_->setText(tr("Fitting %1 on %2...").arg(s, dataLabel_));
  poll_->start();
  worker_->start();
  return true;
}

void IdentificationPanel::cancel() { cancelFlag_ = true; }

void IdentificationPanel::finish() {
  poll_->stop();
  worker_->deleteLater();
  worker_ = nullptr;
  fit_->setEnabled(true);
  scanButton_->setEnabled(true);
  cancel_->setEnabled(false);
  bool ok = false;
  if (!pendingError_.isEmpty()) {
    message_->setText(tr("Not fitted: %1").arg(pendingError_));
  } else if (cancelFlag_.load() && !(pendingNn_ && pendingNn_->bestEpoch > 0)) {
    message_->setText(tr("Cancelled; the last model stays."));
  } else if (pendingPoly_ || pendingNn_) {
    poly_.reset();
    nn_.reset();
    if (pendingPoly_) {
      poly_ = *pendingPoly_;
      poly_->u0 = u0_;
      poly_->y0 = y0_;
      validation_ = ident::validate(*poly_, check_.u, check_.y);
      simTrain_ = poly_->simulate(train_.u, train_.y);
      simCheck_ = poly_->simulate(check_.u, check_.y);
    } else {
      nn_ = *pendingNn_;
      simTrain_ = nn_->simulate(train_.u, train_.y);
      simCheck_ = nn_->simulate(check_.u, check_.y);
      validation_ = {};
      validation_.fitPercent = ident::fitPercent(check_.y, simCheck_);
      validation_.oneStepFitPercent = ident::fitPercent(check_.y, nn_->predict(check_.u, check_.y));
      validation_.correlations = ident::residualCorrelations(check_.u, check_.y - nn_->predict(check_.u, check_.y));
    }
    const double trainFit = ident::fitPercent(train_.y, simTrain_);
    // QString::arg takes "%" literally: one is one.
    message_->setText(tr("%1: fit %2 %, validation fit %3 %, one-step %4 %")
                          .arg(structure_->currentText(), fixed(trainFit, 2), fixed(validation_.fitPercent, 2),
                               fixed(validation_.oneStepFitPercent, 2)) +
                      (cancelFlag_.load() ? tr(" (cancelled: the best epoch so far)") : QString()));
    progress_->setValue(100);
    addModelRow();
    ok = true;
  }
  save_->setEnabled(poly_ || nn_);
  apply_->setEnabled(poly_.has_value());
  pendingPoly_.reset();
  pendingNn_.reset();
  redraw();
  emit fitFinished(ok);
}

void IdentificationPanel::addModelRow() {
  const int r = models_->rowCount();
  models_->insertRow(r);
  QString orders;
  if (poly_) {
    const auto o = poly_->orders();
    orders = QStringLiteral("na %1 nb %2 nc %3 nd %4 nf %5 nk %6").arg(o.na).arg(o.nb).arg(o.nc).arg(o.nd).arg(o.nf).arg(o.nk);
  } else if (nn_) {
    QStringList sizes;
    for (int s : nn_->layers) sizes << QString::number(s);
    orders = sizes.join(QStringLiteral("-")) + tr(", %1 epochs").arg(nn_->trainLoss.size());
  }
  const double trainFit = ident::fitPercent(train_.y, simTrain_);
  const auto& c = validation_.correlations;
  const QStringList cells{structure_->currentText() + QStringLiteral(" (") + dataLabel_ + QStringLiteral(")"), orders,
                          fixed(trainFit, 2), fixed(validation_.fitPercent, 2), fixed(validation_.oneStepFitPercent, 2),
                          tr("%1 % of lags outside").arg(100 * c.autoOutside(), 0, 'f', 0)};
  for (int k = 0; k < cells.size(); ++k) models_->setItem(r, k, new QTableWidgetItem(cells[k]));
}

bool IdentificationPanel::orderScan() {
  if (busy() || !hasData()) {
    message_->setText(busy() ? tr("A fit is running; cancel it first.") : tr("No data: run an excitation or load a CSV first."));
    return false;
  }
  try {
    const auto rows = ident::arxOrderScan(train_, 1, 4, 1, 4, nk_->value());
    scan_->setRowCount(static_cast<int>(rows.size()));
    for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
      const auto& row = rows[static_cast<std::size_t>(r)];
      const ident::PolyModel m = ident::fitArx(train_, row.na, row.nb, row.nk);
      const bool stable = ident::isStable(m.A);
      const QStringList cells{QString::number(row.na), QString::number(row.nb), QString::number(row.parameters),
                              fixed(row.aic, 1), QString::number(row.fpe, 'e', 3),
                              stable ? fixed(ident::fitPercent(check_.y, m.simulate(check_.u, check_.y)), 2) : tr("unstable")};
      for (int k = 0; k < cells.size(); ++k) scan_->setItem(r, k, new QTableWidgetItem(cells[k]));
    }
    message_->setText(tr("Order scan: the least AIC is na %1, nb %2").arg(rows[0].na).arg(rows[0].nb));
  } catch (const std::exception& e) {
    message_->setText(tr("No order scan: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  return true;
}

bool IdentificationPanel::saveModel(const QString& path) {
  nlohmann::json j;
  if (poly_) j = ident::toJson(*poly_);
  else if (nn_) {
    j = ident::toJson(*nn_);
    j["u0"] = u0_;
    j["y0"] = y0_;
  } else {
    message_->setText(tr("Nothing to save: fit a model first."));
    return false;
  }
  std::ofstream f(path.toStdString());
  if (!(f << j.dump(2) << "\n")) {
    message_->setText(tr("Not saved: %1 cannot be written").arg(path));
    return false;
  }
  message_->setText(tr("Saved to %1").arg(path));
  return true;
}

void IdentificationPanel::redraw() {
  for (auto* p : plots()) clearCurves(p);
  if (hasData()) {
    const double offset = tTrain_.empty() ? 0 : tTrain_.back() + train_.dt;
    std::vector<double> tc;
    for (double t : tCheck_) tc.push_back(t - (tCheck_.empty() ? 0 : tCheck_.front()) + offset);  // validation after training
    auto abs = [&](const Eigen::VectorXd& v) {
      std::vector<double> out = toStd(v);
      for (double& x : out) x += y0_;
      return out;
    };
    addCurve(outPlot_, tr("measured (training)"), tTrain_, abs(train_.y), QColor(30, 90, 200), false);
    addCurve(outPlot_, tr("measured (validation)"), tc, abs(check_.y), QColor(20, 150, 60), false);
    if (simTrain_.size() == train_.y.size() && (poly_ || nn_)) {
      addCurve(outPlot_, tr("model"), tTrain_, abs(simTrain_), QColor(200, 40, 40), true);
      addCurve(outPlot_, tr("model (validation)"), tc, abs(simCheck_), QColor(200, 40, 40), true);
    }
  }
  const auto& c = validation_.correlations;
  if ((poly_ || nn_) && !c.auto_.empty()) {
    std::vector<double> lag, lagC;
    for (std::size_t k = 0; k < c.auto_.size(); ++k) lag.push_back(static_cast<double>(k));
    for (int k = -c.maxLag; k <= c.maxLag; ++k) lagC.push_back(k);
    addCurve(corrPlot_, tr("residual autocorrelation"), lag, c.auto_, QColor(30, 90, 200), false);
    addCurve(corrPlot_, tr("input-residual cross-correlation"), lagC, c.cross, QColor(200, 120, 20), false);
    addCurve(corrPlot_, tr("99 % bound"), {-double(c.maxLag), double(c.maxLag)}, {c.bound, c.bound}, Qt::gray, true);
    auto* lower = addCurve(corrPlot_, tr("-99 % bound"), {-double(c.maxLag), double(c.maxLag)}, {-c.bound, -c.bound}, Qt::gray, true);
    lower->setItemAttribute(QwtPlotItem::Legend, false);  // "99 % bound" names the pair
  }
  if (nn_) {
    std::vector<double> ep;
    for (std::size_t k = 0; k < nn_->trainLoss.size(); ++k) ep.push_back(static_cast<double>(k + 1));
    addCurve(lossPlot_, tr("training"), ep, nn_->trainLoss, QColor(30, 90, 200), false);
    addCurve(lossPlot_, tr("validation"), ep, nn_->validationLoss, QColor(20, 150, 60), false);
  }
  for (auto* p : plots()) p->replot();
}

}  // namespace wb::widgets
