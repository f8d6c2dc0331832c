// SPDX-License-Identifier: Apache-2.0
#pragma once
// System identification of one axis, as a student runs it: data from an excitation of the
// simulated robot (step, square, PRBS, chirp) or from any CSV (choosing the time, input and
// output columns; validation on the last part or on a second file); a structure (ARX, ARMAX,
// OE, Box-Jenkins, the neural model) and its orders, with the ARX order scan (AIC, FPE);
// the fit on a worker thread with progress and cancel; plots of measured against simulated
// output (training and validation), the residuals' correlations with their 99 % bounds, the
// neural model's loss per epoch; a table of every model fitted; save a model, or hand it to
// the simulated robot as the axis's response.
#include <QString>
#include <QWidget>
#include <memory>
#include <optional>
#include <vector>

#include "ident/Workflow.hpp"
#include "session/Session.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QStackedWidget;
class QTableWidget;
class QwtPlot;

namespace wb::widgets {

class WorkerTask;

class IdentificationPanel : public QWidget {
  Q_OBJECT
 public:
  explicit IdentificationPanel(QWidget* parent = nullptr);
  ~IdentificationPanel() override;

  /// The robot excitations run on (a shipped name or a file) and its joint count.
  void setRobot(const QString& nameOrPath, int dof);

  // What a test drives; the buttons call the same.
  /// Excite the chosen axis of the simulated robot: training and validation data (a second,
  /// different run). False and a message when the options are refused.
  bool runExcitation();
  /// Load a CSV (and optionally a validation CSV) with the chosen columns.
  bool loadFiles(const QString& data, const QString& validation, const QString& time, const QString& input,
                 const QString& output);
  /// Fit the chosen structure on a worker thread; emits fitFinished.
  bool fit();
  void cancel();
  bool orderScan();
  bool busy() const;
  bool hasData() const { return data_.train.y.size() > 0; }
  /// Save the current model (JSON); false and a message on failure.
  bool saveModel(const QString& path);

  void setStructure(const QString& name);  ///< arx, armax, oe, bj, nn
  void setOrders(int na, int nb, int nc, int nd, int nf, int nk);
  void setEpochs(int epochs);
  /// The data's source and files, the structure and orders, the models fitted, for a session.
  session::IdentSetup setup() const;
  /// Set them from a session: the data is loaded again (the files read, or the excitation
  /// run again when a model was fitted on it), the table's rows come back and the current
  /// model is evaluated on the data. What does not fit is named in the list returned.
  QStringList applySetup(const session::IdentSetup& s);
  QTableWidget* modelTable() const { return models_; }
  QTableWidget* scanTable() const { return scan_; }
  QLabel* message() const { return message_; }
  QList<QwtPlot*> plots() const;
  /// The current model's validation fit [%]; nullopt before a fit.
  std::optional<double> validationFit() const;

 signals:
  void fitFinished(bool ok);
  /// "Apply to the simulated robot": axis from 1 and the model's JSON.
  void applyRequested(int axis, const QString& modelJson);

 private:
  void finish(const QString& error);
  void redraw();
  void updateOrderFields();
  void addModelRow();

  QString robot_ = QStringLiteral("rv2f");
  QComboBox *source_, *signal_, *structure_, *timeCol_, *inCol_, *outCol_;
  QSpinBox *axis_, *na_, *nb_, *nc_, *nd_, *nf_, *nk_, *epochs_;
  QDoubleSpinBox *amplitude_, *duration_, *periodMs_, *split_;
  QLineEdit *file_, *validationFile_, *hidden_;
  QStackedWidget* sourceStack_;
  QPushButton *excite_, *fit_, *cancel_, *scanButton_, *save_, *apply_;
  QProgressBar* progress_;
  QLabel* message_;
  QwtPlot *outPlot_, *corrPlot_, *lossPlot_;
  QTableWidget *models_, *scan_;
  WorkerTask* task_;

  ident::PreparedData data_;
  QString dataLabel_;
  std::optional<ident::FittedModel> model_, pending_;  // the current one and the one a fit makes
  int modelRow_ = -1;                                  // model_'s row in the Models table
  ident::Evaluation eval_;                             // the current model's
};

}  // namespace wb::widgets
