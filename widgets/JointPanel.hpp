#pragma once
#include <QVector>
#include <QWidget>
#include <vector>

#include "model/RobotModel.hpp"

class QSlider;
class QDoubleSpinBox;
class QPushButton;
class QGridLayout;

namespace wb::widgets {

/// One slider and spin box per joint, limited to the robot's range (degrees for revolute
/// joints, millimetres for prismatic ones); emits the joint vector in SI units.
class JointPanel : public QWidget {
  Q_OBJECT
 public:
  explicit JointPanel(QWidget* parent = nullptr);
  void setRobot(const model::RobotModel& m);
  /// Show q (SI) without emitting jointsChanged.
  void setJointValues(const QVector<double>& q);
  QVector<double> jointValues() const { return q_; }

  QSlider* slider(int i) const { return rows_.at(i).slider; }
  QDoubleSpinBox* spinBox(int i) const { return rows_.at(i).spin; }
  QPushButton* homeButton() const { return home_; }
  /// True while the user drags a slider or edits a value (live values must not fight the hand).
  bool isEditing() const;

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
  static constexpr double kSliderSteps = 10.0;  // slider ticks per shown unit (0.1 deg / 0.1 mm)

  std::vector<Row> rows_;
  QVector<double> q_, home_q_;
  QGridLayout* grid_ = nullptr;
  QPushButton* home_ = nullptr;
};

}  // namespace wb::widgets
