// SPDX-License-Identifier: Apache-2.0
#pragma once
// Controller explorer: pick a robot, a controller and its bandwidth (with stability hints),
// or the NMPC with its solver, horizon and Cartesian sphere obstacles; run the robot's joint
// sweep in virtual time on a worker thread (progress, cancel); plots of q and its reference,
// the tracking error with the NMPC's cost, the torque, and the step time with the obstacle
// clearance; the previous run stays overlaid (dashed) for comparison; export PNG/SVG/PDF
// and CSV. The NMPC can also be handed to the engine live (runLiveRequested). A run whose
// loop diverged says when, reports no final error, and is plotted clipped and without
// rescaling the axes, so the run before it stays readable. Typed values outside a box's
// range are announced, not clamped (RangeGuard).
#include <QVector4D>
#include <QVector>
#include <QWidget>
#include <atomic>
#include <memory>
#include <optional>

#include "session/Session.hpp"
#include "study/ControllerRun.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QTimer;
class QwtPlot;
class QwtPlotCurve;

namespace wb::widgets {

class WorkerTask;

class ControllerExplorerPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ControllerExplorerPanel(QWidget* parent = nullptr);
  ~ControllerExplorerPanel() override;

  void setRobot(const QString& name);
  void setController(const QString& name);
  void setBandwidth(double radPerSecond);
  void setPeriodMs(double ms);
  void setHorizon(const QString& preset);  ///< "20ms" or "90ms"
  void addSphere(double x, double y, double z, double radius);
  /// The controller, its parameters and the spheres, for a session.
  session::ExplorerSetup setup() const;
  /// Set them from a session; what does not fit (an unknown controller, a value outside a
  /// box's range) is named in the list returned and left as it was.
  QStringList applySetup(const session::ExplorerSetup& s);
  /// The spheres typed in the table; on a bad cell, empty with `error` naming row and field.
  std::vector<nmpc::Sphere> spheres(QString* error = nullptr) const;

  bool isRunning() const;
  const std::optional<study::ControllerRun>& lastRun() const { return last_; }
  const std::optional<study::ControllerRun>& previousRun() const { return previous_; }
  QString message() const;
  QString stabilityHint() const;
  std::vector<QwtPlot*> plots() const { return {qPlot_, errPlot_, tauPlot_, stepPlot_}; }

  /// Whether an engine is connected (the live NMPC button needs one).
  /// Whether *Run NMPC live* may run; `why` is its tooltip when not (empty: not connected).
  void setLiveAvailable(bool on, const QString& why = QString());
  QPushButton* liveButton() const { return live_; }

  bool exportPlot(const QString& file);       ///< png, svg or pdf
  bool exportCsv(const QString& file) const;  ///< the last run

 public slots:
  /// Start a run (refused with a message while one runs or the input is bad).
  bool run();
  void cancel();

 signals:
  void runFinished(bool ok);
  /// The NMPC live on the engine: solver ("powell"/"lm"), horizon preset, spheres (x, y, z, r).
  void runLiveRequested(const QString& solver, const QString& horizon, const QVector<QVector4D>& spheres);
  /// The valid spheres of the table, whenever it changes (for the 3D view).
  void spheresChanged(const QVector<QVector4D>& spheres);

 private:
  void updateHint();
  void finish(const QString& error);
  void redraw();
  /// Degrees per plotted joint unit: 180/pi for an arm of revolute joints, 1 when one slides.
  double angleScale(const study::ControllerRun& run) const;

  QComboBox *robot_ = nullptr, *controller_ = nullptr, *horizon_ = nullptr;
  QDoubleSpinBox *bandwidth_ = nullptr, *periodMs_ = nullptr;
  QSpinBox* joint_ = nullptr;
  QTableWidget* spheres_ = nullptr;
  QLabel *hint_ = nullptr, *message_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QPushButton *run_ = nullptr, *cancel_ = nullptr, *live_ = nullptr;
  bool liveAvailable_ = false;
  QString liveWhy_;
  void publishSpheres();
  QwtPlot *qPlot_ = nullptr, *errPlot_ = nullptr, *tauPlot_ = nullptr, *stepPlot_ = nullptr;
  WorkerTask* task_ = nullptr;
  std::optional<study::ControllerRun> pending_;  // what the running task makes
  std::optional<study::ControllerRun> last_, previous_;
};

}  // namespace wb::widgets
