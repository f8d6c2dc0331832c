// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <QVector>
#include <QWidget>
#include <vector>

#include "model/RobotModel.hpp"

class QSlider;
class QDoubleSpinBox;
class QPushButton;
class QGridLayout;
class QLabel;

namespace wb::widgets {

/// One slider and spin box per joint, limited to the robot's range (degrees for revolute
/// joints, millimetres for prismatic ones); emits the joint vector in SI units.
/// Live (driving a connected arm), a target is sent only on an explicit act: releasing a
/// dragged handle, or a spin-box value confirmed with Enter or by leaving the box. Groove
/// clicks, arrow keys on a slider and the wheel over either do not send anything.
class JointPanel : public QWidget {
  Q_OBJECT
 public:
  explicit JointPanel(QWidget* parent = nullptr);
  ~JointPanel() override;
  void setRobot(const model::RobotModel& m);
  /// Show q (SI) without emitting jointsChanged.
  void setJointValues(const QVector<double>& q);
  QVector<double> jointValues() const { return q_; }

  QSlider* slider(int i) const { return rows_.at(i).slider; }
  QDoubleSpinBox* spinBox(int i) const { return rows_.at(i).spin; }
  QPushButton* homeButton() const { return home_; }
  /// The last refusal of a typed value outside a joint's range (empty when none).
  QString message() const;
  /// True while the user drags a slider or edits a value (live values must not fight the hand).
  bool isEditing() const;
  /// Drive a connected arm (explicit acts only) or the model (every change at once).
  void setLive(bool live);
  bool live() const { return live_; }
  /// Refuse every change, with `reason` as the tooltip (empty: accept again).
  void setLocked(const QString& reason);
  QString lockReason() const { return lockReason_; }

 public slots:
  void home();

 signals:
  void jointsChanged(const QVector<double>& q);

 private:
  struct Row {
    QSlider* slider = nullptr;
    QDoubleSpinBox* spin = nullptr;
    double toDisplay = 1;  // SI -> shown unit
  };
  void setFromDisplay(int i, double shown, bool fromSlider);
  void commitSpin(int i);
  bool eventFilter(QObject* o, QEvent* e) override;
  void applyLock();
  static constexpr double kSliderSteps = 10.0;  // slider ticks per shown unit (0.1 deg / 0.1 mm)

  std::vector<Row> rows_;
  QVector<double> q_, home_q_;
  QGridLayout* grid_ = nullptr;
  QPushButton* home_ = nullptr;
  QLabel* message_ = nullptr;
  bool live_ = false;
  QString lockReason_;
  std::vector<QString> tips_;
};

}  // namespace wb::widgets
