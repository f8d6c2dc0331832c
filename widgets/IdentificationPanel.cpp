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
#include <QVBoxLayout>
#include <cmath>
#include <stdexcept>
#include <nlohmann/json.hpp>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_scale_engine.h>

#include "PlotKit.hpp"
#include "RangeGuard.hpp"
#include "Units.hpp"
#include "WorkerTask.hpp"
#include "ident/Estimation.hpp"
#include "ident/Excitation.hpp"
#include "ident/Workflow.hpp"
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
    const QString p = openFileName(this, QStringLiteral("ident-data"), tr("Identification data"),
                                   tr("CSV (*.csv);;All files (*)"));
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
  structure_->addItems(
      {QStringLiteral("arx"), QStringLiteral("armax"), QStringLiteral("oe"), QStringLiteral("bj"), QStringLiteral("nn")});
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
  for (auto [label, box] : std::vector<std::pair<const char*, QSpinBox*>>{
           {"na", na_}, {"nb", nb_}, {"nc", nc_}, {"nd", nd_}, {"nf", nf_}, {"nk", nk_}}) {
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
    const QString p = saveFileName(this, QStringLiteral("model"), tr("Save model"), QStringLiteral("axis-model.json"),
                                   tr("JSON (*.json)"));
    if (!p.isEmpty()) saveModel(p);
  });
  connect(apply_, &QPushButton::clicked, this, [this] {
    if (!model_ || !model_->poly) return;
    emit applyRequested(axis_->value(), QString::fromStdString(ident::toJson(*model_->poly).dump()));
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
  models_->setHorizontalHeaderLabels(
      {tr("model"), tr("orders"), tr("fit [%]"), tr("validation fit [%]"), tr("one-step [%]"), tr("residuals white")});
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

  task_ = new WorkerTask(this);
  connect(task_, &WorkerTask::progressed, this, [this](double share) { progress_->setValue(static_cast<int>(100 * share)); });
  updateOrderFields();
}

// The task (a child) cancels and joins its work before the data it reads goes.
IdentificationPanel::~IdentificationPanel() { delete task_; }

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

session::IdentSetup IdentificationPanel::setup() const {
  session::IdentSetup s;
  s.source = source_->currentIndex() == 1 ? "file" : "excitation";
  s.axis = axis_->value();
  s.signal = signal_->currentText().toStdString();
  s.amplitude = amplitude_->value();
  s.duration = duration_->value();
  s.periodMs = periodMs_->value();
  s.split = split_->value();
  s.dataFile = file_->text().trimmed().isEmpty() ? std::string() : QFileInfo(file_->text().trimmed()).absoluteFilePath().toStdString();
  s.validationFile = validationFile_->text().trimmed().isEmpty()
                         ? std::string()
                         : QFileInfo(validationFile_->text().trimmed()).absoluteFilePath().toStdString();
  s.timeColumn = timeCol_->currentText().toStdString();
  s.inputColumn = inCol_->currentText().toStdString();
  s.outputColumn = outCol_->currentText().toStdString();
  s.structure = structure_->currentText().toStdString();
  s.orders = {na_->value(), nb_->value(), nc_->value(), nd_->value(), nf_->value(), nk_->value()};
  s.epochs = epochs_->value();
  s.hidden = hidden_->text().toStdString();
  for (int r = 0; r < models_->rowCount(); ++r) {
    session::IdentSetup::Model m;
    for (int c = 0; c < models_->columnCount(); ++c)
      m.cells.push_back(models_->item(r, c) ? models_->item(r, c)->text().toStdString() : std::string());
    if (r == modelRow_ && model_) m.json = ident::toJson(*model_).dump();
    s.models.push_back(std::move(m));
  }
  s.current = model_ ? modelRow_ : -1;
  return s;
}

QStringList IdentificationPanel::applySetup(const session::IdentSetup& s) {
  if (busy()) return {tr("a fit is running: the identification was not restored")};
  QStringList problems;
  auto spin = [&](QSpinBox* box, int v, const QString& what) {
    if (v >= box->minimum() && v <= box->maximum()) box->setValue(v);
    else problems << tr("%1 %2 is outside %3–%4").arg(what).arg(v).arg(box->minimum()).arg(box->maximum());
  };
  auto dspin = [&](QDoubleSpinBox* box, double v, const QString& what) {
    if (v >= box->minimum() && v <= box->maximum()) box->setValue(v);
    else problems << tr("%1 %2 is outside %3–%4").arg(what).arg(v).arg(box->minimum()).arg(box->maximum());
  };
  source_->setCurrentIndex(s.source == "file" ? 1 : 0);
  spin(axis_, s.axis, tr("the axis"));
  if (!s.signal.empty()) {
    if (signal_->findText(QString::fromStdString(s.signal)) >= 0) signal_->setCurrentText(QString::fromStdString(s.signal));
    else problems << tr("the signal '%1' is not one of prbs, square, step, chirp").arg(QString::fromStdString(s.signal));
  }
  if (s.amplitude != 0) dspin(amplitude_, s.amplitude, tr("the amplitude [rad]"));
  if (s.duration != 0) dspin(duration_, s.duration, tr("the duration [s]"));
  if (s.periodMs != 0) dspin(periodMs_, s.periodMs, tr("the period [ms]"));
  if (s.split != 0) dspin(split_, s.split, tr("the training share"));
  file_->setText(QString::fromStdString(s.dataFile));
  validationFile_->setText(QString::fromStdString(s.validationFile));
  const QStringList cols = s.dataFile.empty() ? QStringList() : csvHeader(QString::fromStdString(s.dataFile));
  const std::string* chosen[] = {&s.timeColumn, &s.inputColumn, &s.outputColumn};
  QComboBox* boxes[] = {timeCol_, inCol_, outCol_};
  for (int k = 0; k < 3; ++k) {
    boxes[k]->clear();
    boxes[k]->addItems(cols);
    boxes[k]->setCurrentText(QString::fromStdString(*chosen[k]));
  }
  structure_->setCurrentText(QString::fromStdString(s.structure));
  spin(na_, s.orders[0], QStringLiteral("na"));
  spin(nb_, s.orders[1], QStringLiteral("nb"));
  spin(nc_, s.orders[2], QStringLiteral("nc"));
  spin(nd_, s.orders[3], QStringLiteral("nd"));
  spin(nf_, s.orders[4], QStringLiteral("nf"));
  spin(nk_, s.orders[5], QStringLiteral("nk"));
  if (s.epochs > 0) spin(epochs_, s.epochs, tr("the epochs"));
  if (!s.hidden.empty()) hidden_->setText(QString::fromStdString(s.hidden));

  // The data again, then the rows and the current model on it; nothing of the data before.
  data_ = ident::PreparedData{};
  dataLabel_.clear();
  bool haveData = false;
  if (s.source == "file" && !s.dataFile.empty()) {
    haveData = loadFiles(file_->text(), validationFile_->text(), timeCol_->currentText(), inCol_->currentText(),
                         outCol_->currentText());
    if (!haveData) problems << message_->text();
  } else if (s.source == "excitation" && s.current >= 0) {
    haveData = runExcitation();
    if (!haveData) problems << message_->text();
  }
  models_->setRowCount(0);
  for (const auto& m : s.models) {
    const int r = models_->rowCount();
    models_->insertRow(r);
    for (int c = 0; c < static_cast<int>(m.cells.size()) && c < models_->columnCount(); ++c)
      models_->setItem(r, c, new QTableWidgetItem(QString::fromStdString(m.cells[static_cast<std::size_t>(c)])));
  }
  model_.reset();
  modelRow_ = -1;
  eval_ = ident::Evaluation{};
  if (s.current >= 0 && static_cast<std::size_t>(s.current) < s.models.size() && !s.models[s.current].json.empty()) {
    try {
      model_ = ident::fittedModelFromJson(nlohmann::json::parse(s.models[s.current].json));
      modelRow_ = s.current;
      if (haveData) eval_ = ident::evaluate(*model_, data_);
      message_->setText(haveData ? tr("Restored the model %1 on %2.").arg(QString::fromStdString(s.structure), dataLabel_)
                                 : tr("Restored the model %1 (its data is not loaded).").arg(QString::fromStdString(s.structure)));
    } catch (const std::exception& e) {
      model_.reset();
      modelRow_ = -1;
      problems << tr("the current model was not restored: %1").arg(QString::fromStdString(e.what()));
    }
  }
  save_->setEnabled(model_.has_value());
  apply_->setEnabled(model_ && model_->poly);
  redraw();
  return problems;
}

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
  if (!model_) return std::nullopt;
  return eval_.validation.fitPercent;
}

bool IdentificationPanel::runExcitation() {
  if (busy()) return false;
  try {
    const model::RobotModel m = model::loadRobot(robot_.toStdString());
    ident::ExcitationOptions o;
    if (!ident::parseSignal(signal_->currentText().toStdString(), o.signal))
      throw std::invalid_argument("unknown signal " + signal_->currentText().toStdString());
    o.amplitude = amplitude_->value();
    o.duration = duration_->value();
    o.bitTime = std::max(0.05, 10 * periodMs_->value() * 1e-3);
    o.period = std::max(0.5, duration_->value() / 4);
    data_ = ident::exciteForIdentification(m, axis_->value(), o, periodMs_->value() * 1e-3);
    dataLabel_ = tr("%1 axis %2, %3 %4").arg(robot_).arg(axis_->value()).arg(signal_->currentText(), degrees(o.amplitude, 2));
    QString w;
    for (const auto& s : data_.warnings) w += QStringLiteral(" ") + QString::fromStdString(s);
    message_->setText(tr("Excited %1: %2 training and %3 validation samples at %4 ms.%5")
                          .arg(dataLabel_)
                          .arg(data_.train.y.size())
                          .arg(data_.check.y.size())
                          .arg(fixed(periodMs_->value(), 2), w));
  } catch (const std::exception& e) {
    message_->setText(tr("Not excited: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  model_.reset();
  modelRow_ = -1;
  redraw();
  return true;
}

bool IdentificationPanel::loadFiles(const QString& data, const QString& validation, const QString& time, const QString& input,
                                    const QString& output) {
  if (busy()) return false;
  try {
    const ident::LoadedData d = ident::loadCsv(data.toStdString(), time.toStdString(), input.toStdString(), output.toStdString());
    ident::LoadedData v;
    const bool separate = !validation.trimmed().isEmpty();
    if (separate)
      v = ident::loadCsv(validation.trimmed().toStdString(), time.toStdString(), input.toStdString(), output.toStdString());
    data_ = ident::prepareData(d, separate ? &v : nullptr, split_->value());
    dataLabel_ = QFileInfo(data).fileName();
    // The fields show what was loaded (a session keeps them).
    source_->setCurrentIndex(1);
    file_->setText(data);
    validationFile_->setText(validation.trimmed());
    const QString chosen[] = {time, input, output};
    QComboBox* boxes[] = {timeCol_, inCol_, outCol_};
    for (int k = 0; k < 3; ++k) {
      if (boxes[k]->findText(chosen[k]) < 0) boxes[k]->addItem(chosen[k]);
      boxes[k]->setCurrentText(chosen[k]);
    }
    QStringList warnings;
    for (const auto& w : data_.warnings) warnings << QString::fromStdString(w);
    message_->setText(tr("Loaded %1: %2 training and %3 validation samples at %4 ms.%5")
                          .arg(dataLabel_)
                          .arg(data_.train.y.size())
                          .arg(data_.check.y.size())
                          .arg(fixed(data_.train.dt * 1e3, 3))
                          .arg(warnings.isEmpty() ? QString() : tr(" Warning: ") + warnings.join(QStringLiteral(" "))));
  } catch (const std::exception& e) {
    message_->setText(tr("Not loaded: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  model_.reset();
  modelRow_ = -1;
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
  ident::ModelSpec spec;
  spec.structure = s.toStdString();
  if (s == QLatin1String("nn")) {
    spec.neural.epochs = epochs_->value();
    try {
      spec.neural.hidden = ident::parseHiddenLayers(hidden_->text().toStdString());
    } catch (const std::invalid_argument& e) {
      message_->setText(tr("Not fitted: %1").arg(QString::fromStdString(e.what())));
      return false;
    }
    spec.neural.cancel = task_->cancelFlag();
    const int epochs = spec.neural.epochs;
    spec.neural.progress = [p = task_->progress(), epochs](int epoch, double, double) {
      *p = static_cast<double>(epoch) / epochs;
    };
  } else {
    spec.orders.na = na_->value();
    spec.orders.nb = nb_->value();
    spec.orders.nc = nc_->value();
    spec.orders.nd = nd_->value();
    spec.orders.nf = nf_->value();
    spec.orders.nk = nk_->value();
    spec.pem.cancel = task_->cancelFlag();
    spec.pem.progress = [p = task_->progress()](int it, double) { *p = std::min(0.99, it / 30.0); };
  }
  pending_.reset();
  task_->start([this, spec, data = data_] { pending_ = ident::identify(data, spec); },
               [this](const QString& error) { finish(error); });
  fit_->setEnabled(false);
  scanButton_->setEnabled(false);
  cancel_->setEnabled(true);
  message_->setText(tr("Fitting %1 on %2...").arg(s, dataLabel_));
  return true;
}

void IdentificationPanel::cancel() { task_->cancel(); }
bool IdentificationPanel::busy() const { return task_->running(); }

void IdentificationPanel::finish(const QString& error) {
  fit_->setEnabled(true);
  scanButton_->setEnabled(true);
  cancel_->setEnabled(false);
  const bool cancelled = task_->cancelRequested();
  bool ok = false;
  if (!error.isEmpty()) {
    message_->setText(tr("Not fitted: %1").arg(error));
  } else if (cancelled && !(pending_ && pending_->neural && pending_->neural->bestEpoch > 0)) {
    message_->setText(tr("Cancelled; the last model stays."));
  } else if (pending_) {
    model_ = std::move(pending_);
    eval_ = ident::evaluate(*model_, data_);
    // QString::arg takes "%" literally: one is one.
    message_->setText(tr("%1: fit %2 %, validation fit %3 %, one-step %4 %")
                          .arg(structure_->currentText(), fixed(eval_.trainFitPercent, 2), fixed(eval_.validation.fitPercent, 2),
                               fixed(eval_.validation.oneStepFitPercent, 2)) +
                      (cancelled ? tr(" (cancelled: the best epoch so far)") : QString()));
    progress_->setValue(100);
    addModelRow();
    modelRow_ = models_->rowCount() - 1;
    ok = true;
  }
  save_->setEnabled(model_.has_value());
  apply_->setEnabled(model_ && model_->poly);
  pending_.reset();
  redraw();
  emit fitFinished(ok);
}

void IdentificationPanel::addModelRow() {
  const int r = models_->rowCount();
  models_->insertRow(r);
  QString orders;
  if (model_->poly) {
    const auto o = model_->poly->orders();
    orders = QStringLiteral("na %1 nb %2 nc %3 nd %4 nf %5 nk %6").arg(o.na).arg(o.nb).arg(o.nc).arg(o.nd).arg(o.nf).arg(o.nk);
  } else {
    QStringList sizes;
    for (int s : model_->neural->layers) sizes << QString::number(s);
    orders = sizes.join(QStringLiteral("-")) + tr(", %1 epochs").arg(model_->neural->trainLoss.size());
  }
  const auto& c = eval_.validation.correlations;
  const QStringList cells{structure_->currentText() + QStringLiteral(" (") + dataLabel_ + QStringLiteral(")"),
                          orders,
                          fixed(eval_.trainFitPercent, 2),
                          fixed(eval_.validation.fitPercent, 2),
                          fixed(eval_.validation.oneStepFitPercent, 2),
                          tr("%1 % of lags outside").arg(100 * c.autoOutside(), 0, 'f', 0)};
  for (int k = 0; k < cells.size(); ++k) models_->setItem(r, k, new QTableWidgetItem(cells[k]));
}

bool IdentificationPanel::orderScan() {
  if (busy() || !hasData()) {
    message_->setText(busy() ? tr("A fit is running; cancel it first.") : tr("No data: run an excitation or load a CSV first."));
    return false;
  }
  try {
    const auto rows = ident::orderScan(data_, 1, 4, 1, 4, nk_->value());
    scan_->setRowCount(static_cast<int>(rows.size()));
    for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
      const auto& s = rows[static_cast<std::size_t>(r)];
      const QStringList cells{QString::number(s.row.na),          QString::number(s.row.nb),
                              QString::number(s.row.parameters),  fixed(s.row.aic, 1),
                              QString::number(s.row.fpe, 'e', 3), s.stable ? fixed(s.validationFitPercent, 2) : tr("unstable")};
      for (int k = 0; k < cells.size(); ++k) scan_->setItem(r, k, new QTableWidgetItem(cells[k]));
    }
    message_->setText(tr("Order scan: the least AIC is na %1, nb %2").arg(rows[0].row.na).arg(rows[0].row.nb));
  } catch (const std::exception& e) {
    message_->setText(tr("No order scan: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  return true;
}

bool IdentificationPanel::saveModel(const QString& path) {
  if (!model_) {
    message_->setText(tr("Nothing to save: fit a model first."));
    return false;
  }
  try {
    ident::saveModel(*model_, path.toStdString());
  } catch (const std::exception& e) {
    message_->setText(tr("Not saved: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  message_->setText(tr("Saved to %1").arg(path));
  return true;
}

void IdentificationPanel::redraw() {
  for (auto* p : plots()) clearCurves(p);
  if (hasData()) {
    const double offset = data_.tTrain.empty() ? 0 : data_.tTrain.back() + data_.train.dt;
    std::vector<double> tc;
    for (double t : data_.tCheck) tc.push_back(t - data_.tCheck.front() + offset);  // validation after training
    auto abs = [&](const Eigen::VectorXd& v) {
      std::vector<double> out = toStd(v);
      for (double& x : out) x += data_.y0;
      return out;
    };
    addCurve(outPlot_, tr("measured (training)"), data_.tTrain, abs(data_.train.y), QColor(30, 90, 200), false);
    addCurve(outPlot_, tr("measured (validation)"), tc, abs(data_.check.y), QColor(20, 150, 60), false);
    if (model_ && eval_.simTrain.size() == data_.train.y.size()) {
      addCurve(outPlot_, tr("model"), data_.tTrain, abs(eval_.simTrain), QColor(200, 40, 40), true);
      addCurve(outPlot_, tr("model (validation)"), tc, abs(eval_.simCheck), QColor(200, 40, 40), true);
    }
  }
  const auto& c = eval_.validation.correlations;
  if (model_ && !c.auto_.empty()) {
    std::vector<double> lag, lagC;
    for (std::size_t k = 0; k < c.auto_.size(); ++k) lag.push_back(static_cast<double>(k));
    for (int k = -c.maxLag; k <= c.maxLag; ++k) lagC.push_back(k);
    addCurve(corrPlot_, tr("residual autocorrelation"), lag, c.auto_, QColor(30, 90, 200), false);
    addCurve(corrPlot_, tr("input-residual cross-correlation"), lagC, c.cross, QColor(200, 120, 20), false);
    addCurve(corrPlot_, tr("99 % bound"), {-double(c.maxLag), double(c.maxLag)}, {c.bound, c.bound}, Qt::gray, true);
    auto* lower = addCurve(corrPlot_, tr("-99 % bound"), {-double(c.maxLag), double(c.maxLag)}, {-c.bound, -c.bound}, Qt::gray,
                           true);
    lower->setItemAttribute(QwtPlotItem::Legend, false);  // "99 % bound" names the pair
  }
  if (model_ && model_->neural) {
    const ident::NeuralModel& nn = *model_->neural;
    std::vector<double> ep;
    for (std::size_t k = 0; k < nn.trainLoss.size(); ++k) ep.push_back(static_cast<double>(k + 1));
    addCurve(lossPlot_, tr("training"), ep, nn.trainLoss, QColor(30, 90, 200), false);
    addCurve(lossPlot_, tr("validation"), ep, nn.validationLoss, QColor(20, 150, 60), false);
  }
  for (auto* p : plots()) p->replot();
}

}  // namespace wb::widgets
