// SPDX-License-Identifier: Apache-2.0
#pragma once
// Jog panel: connect to the simulated arm or a MELFA controller, jog joints or the tool
// (hold-to-move, or steps), Home, run the current trajectory, record, and the E-stop that is
// always visible. It emits requests as plain data; the window passes them to the engine.
#include <QVector>
#include <QWidget>
#include <vector>

#include "engine/EngineCommand.hpp"
#include "model/RobotModel.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QGridLayout;
class QLabel;
class QLineEdit;
class QPushButton;
class QTimer;

namespace wb::widgets {

class JogPanel : public QWidget {
  Q_OBJECT
 public:
  explicit JogPanel(QWidget* parent = nullptr);
  void setRobot(const model::RobotModel& m);

  /// Fraction of each joint's speed limit a jog uses (the speed selector).
  double speedFraction() const;
  bool stepMode() const;
  QPushButton* eStopButton() const { return estop_; }
  QPushButton* resetButton() const { return reset_; }
  QPushButton* connectButton() const { return connect_; }
  QPushButton* jogButton(int axis, bool plus) const;
  QPushButton* cartesianButton(int component, bool plus) const;
  QPushButton* homeButton() const { return home_; }
  QPushButton* runButton() const { return run_; }
  QLabel* stateLabel() const { return state_; }
  QString stopText() const;
  bool stopped() const { return stopped_; }
  /// The live joint values last shown (SI).
  QVector<double> jointValues() const { return q_; }

  static constexpr double kCartesianLinear = 0.25;   ///< m/s at 100 %
  static constexpr double kCartesianAngular = 1.57;  ///< rad/s at 100 %

 public slots:
  void setConnected(bool connected, const QString& link);
  void setStatus(const wb::engine::EngineStatus& s);
  void setJointValues(const QVector<double>& q);
  void setError(const QString& message);
  /// Whether Run trajectory can run; `why` is its tooltip when not.
  void setTrajectoryAvailable(bool available, const QString& why = QString());
  /// Show the record button's state without emitting recordToggled.
  void setRecording(bool on);

 signals:
  void connectRequested(const QString& spec, double period);
  void disconnectRequested();
  void jogJoint(int axis, double velocity);
  void jogCartesian(const QVector<double>& twist, bool toolFrame);
  void jogStopped();
  void moveRequested(const QVector<double>& target);
  void homeRequested();
  void eStop();
  void resetStop();
  void runTrajectoryRequested();
  void recordToggled(bool on);

 private:
  void pressJoint(int axis, int dir);
  void pressCartesian(int component, int dir);
  void release();
  void repeat();
  /// Motion controls follow the connection and the stop state; each disabled one says why.
  void applyEnabled();

  const model::RobotModel* robot_ = nullptr;
  QComboBox *link_ = nullptr, *period_ = nullptr, *speed_ = nullptr, *frame_ = nullptr;
  QLineEdit* address_ = nullptr;
  QPushButton *connect_ = nullptr, *estop_ = nullptr, *reset_ = nullptr, *home_ = nullptr, *run_ = nullptr, *record_ = nullptr;
  QCheckBox* step_ = nullptr;
  QDoubleSpinBox* stepSize_ = nullptr;
  QLabel *state_ = nullptr, *error_ = nullptr, *stop_ = nullptr;
  QGridLayout* jointGrid_ = nullptr;
  struct JointRow {
    QLabel* value = nullptr;
    QPushButton *minus = nullptr, *plus = nullptr;
    double toDisplay = 1;
  };
  std::vector<JointRow> joints_;
  std::vector<std::pair<QPushButton*, QPushButton*>> cartesian_;
  QVector<double> q_;
  QTimer* repeat_ = nullptr;
  // The jog being held: axis (joint) or component (Cartesian), and direction.
  int heldJoint_ = -1, heldCartesian_ = -1, heldDir_ = 0;
  bool connected_ = false, trajectoryAvailable_ = false, stopped_ = false;
  QString trajectoryWhy_, stopWhy_;
};

}  // namespace wb::widgets
