// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <QMap>
#include <QTimer>
#include <QVector>
#include <QWidget>
#include <memory>

#include "model/RobotModel.hpp"
#include "session/Session.hpp"
#include "trajectory/Study.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;
class QPushButton;
class QSlider;
class QSpinBox;

namespace wb::widgets {

/// Path type and parameters (presets selectable, every value editable, units shown), knots
/// and their placement, the methods to show; recomputes on every change. A bad value keeps
/// the last valid trajectory and says why. Also plays the arm along one approximation.
class TrajectoryPanel : public QWidget {
  Q_OBJECT
 public:
  explicit TrajectoryPanel(QWidget* parent = nullptr);
  void setRobot(const model::RobotModel& m);
  std::shared_ptr<const trajectory::StudyResult> study() const { return study_; }
  QString message() const;
  /// The fields hold a path that does not compute: the message says why, and what is drawn
  /// (and what currentTrajectory() returns) is the last valid one.
  bool hasError() const { return !error_.isEmpty(); }
  QString errorText() const { return error_; }
  bool playing() const;
  /// The approximation the panel animates (the one the jog panel's Run follows), or null.
  std::shared_ptr<const trajectory::JointTrajectory> currentTrajectory() const;
  QString currentMethodName() const;

  /// The panel's inputs, for a session.
  session::TrajectorySetup setup() const;
  /// Set every input from a session and recompute; false and `error` when it does not
  /// compute (the fields then hold it, as typed values would, and the message says why).
  bool applySetup(const session::TrajectorySetup& s, QString& error);
  /// As a robot starts: its first preset, every method shown.
  void reset();

  QComboBox* pathType() const { return type_; }
  QComboBox* presetBox() const { return preset_; }
  QSpinBox* knotCount() const { return knots_; }
  QComboBox* placementBox() const { return placement_; }
  QCheckBox* methodBox(trajectory::Method m) const { return methods_.value(static_cast<int>(m)); }
  QDoubleSpinBox* field(const QString& name) const { return fields_.value(name); }
  QSlider* scrubber() const { return scrub_; }

 public slots:
  void recompute();
  void applyPreset(int index);
  void setPlaying(bool on);

 signals:
  void studyChanged(std::shared_ptr<const trajectory::StudyResult> study);
  /// The arm pose along the animated approximation (SI joint values): a preview, not motion.
  void animatedJoints(const QVector<double>& q);
  /// Playback reached the end of the path and stopped there.
  void playbackEnded();

 private:
  QDoubleSpinBox* addField(QFormLayout* form, const QString& key, const QString& label, double lo, double hi, double step,
                           const QString& unit);
  void showFieldsFor(const QString& type);
  trajectory::PathSpec spec() const;
  /// Put a path, its knots and placement into the fields without recomputing.
  void showSpec(const trajectory::PathSpec& spec, int knots, const QString& placement);
  void showFrame(double t);

  std::unique_ptr<model::RobotModel> robot_;
  std::shared_ptr<const trajectory::StudyResult> study_;
  QComboBox *type_ = nullptr, *preset_ = nullptr, *placement_ = nullptr, *animMethod_ = nullptr;
  QSpinBox* knots_ = nullptr;
  QMap<int, QCheckBox*> methods_;
  QMap<QString, QDoubleSpinBox*> fields_;
  QMap<QString, QWidget*> rows_;
  QFormLayout* form_ = nullptr;
  QLabel* message_ = nullptr;
  QPushButton* play_ = nullptr;
  QSlider* scrub_ = nullptr;
  QDoubleSpinBox* speed_ = nullptr;
  QTimer timer_;
  double animTime_ = 0;
  bool loading_ = false;
  QString error_;
};

}  // namespace wb::widgets
