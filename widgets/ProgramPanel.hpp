// SPDX-License-Identifier: Apache-2.0
#pragma once
// The Program dock: the points of a robot program (taught from the live arm, edited in mm
// and degrees, renamed, deleted), its steps (added, edited, reordered by drag, deleted),
// every edit undoable; the check of the whole program after each change (problem rows red
// with the reason, each step's estimated time and what limits it, the cycle time); Run,
// Pause/Resume, Step, Stop and the speed override of the program running in the engine,
// with the running step highlighted. Files: Open / Save (.wbprog.json), Export MELFA-BASIC.
// The panel plans and shows; the window runs (it knows where the arm is and owns the engine).
#include <QPointer>
#include <QTimer>
#include <QVector>
#include <QWidget>
#include <memory>

#include "model/RobotModel.hpp"
#include "program/Plan.hpp"
#include "program/ProgramRun.hpp"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSlider;
class QTableWidget;
class QTreeWidget;
class QUndoStack;

namespace wb::widgets {

class ProgramPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ProgramPanel(QWidget* parent = nullptr);
  ~ProgramPanel() override;

  void setRobot(std::shared_ptr<const model::RobotModel> m);
  /// The live arm (rad), for Teach here.
  void setLiveJoints(const QVector<double>& q);
  /// Whether motion may be commanded (connected, not stopped); `why` when not.
  void setMotionAllowed(bool allowed, const QString& why);

  const program::Program& program() const { return program_; }
  /// Replace the program (an undoable edit); the file name is kept for Save.
  void setProgram(const program::Program& p, const QString& path = QString());
  bool openFile(const QString& path, QString& error);
  bool saveFile(const QString& path, QString& error);
  QString fileName() const { return path_; }
  bool modified() const;
  /// An empty program for the robot (what New does); false while a program runs.
  bool newProgram();
  /// The check's plan (from the program's first point); never null after setRobot.
  std::shared_ptr<const program::Plan> plan() const { return plan_; }

  /// The program the engine runs now (the window made it); the panel's controls drive it.
  void setRunner(std::shared_ptr<program::ProgramRun> runner);
  std::shared_ptr<program::ProgramRun> runner() const { return runner_; }
  /// The engine let go of the program (a stop): say why and where, drop the runner.
  void endRun(const QString& why);
  /// The share of the programmed speed the override slider asks for (0.01..1).
  double speedOverride() const;

  // Editing, as the buttons do it (tests and the window use these too).
  /// A point at the live arm: joint values, or the tool pose with its configuration; with
  /// `addMove` also a joint move to it at the end of the steps. False when no arm is known.
  bool teachHere(bool cartesian, bool addMove = true);
  void addStep(program::Step::Kind kind);
  void deleteSelectedStep();
  void moveStep(int from, int to);
  QUndoStack* undoStack() const { return undo_; }

  QTableWidget* pointsTable() const { return points_; }
  QTreeWidget* stepsTree() const { return steps_; }
  QPushButton* runButton() const { return run_; }
  QPushButton* pauseButton() const { return pause_; }
  QPushButton* stepButton() const { return step_; }
  QPushButton* stopButton() const { return stop_; }
  QSlider* overrideSlider() const { return override_; }
  QLabel* stateLabel() const { return state_; }
  QLabel* summaryLabel() const { return summary_; }
  /// The row of the step that runs now (-1: none).
  int highlightedStep() const { return highlighted_; }

 signals:
  void planChanged(std::shared_ptr<const wb::program::Plan> plan);
  /// Run the program from where the arm is (stepMode: one step, then pause).
  void runRequested(bool stepMode);
  void goToRequested(const QVector<double>& q);
  void exportRequested();
  void message(const QString& text);

 private:
  class Snapshot;
  void edit(const QString& what, const program::Program& after);
  void apply(const program::Program& p);  // no undo entry: the Snapshot command's redo/undo
  void replan();
  void refreshPoints();
  void refreshSteps();
  void refreshRun();
  void refreshUndo();
  bool running() const;  // a run that has not ended
  void showSelectedPoint();
  void applyPointEdit();
  void renameSelectedPoint();
  void deleteSelectedPoint();
  void editSelectedStep();
  void stepsReordered();
  int selectedPoint() const;
  int selectedStep() const;
  QString stepText(const program::Step& s) const;
  QString newPointName() const;

  std::shared_ptr<const model::RobotModel> model_;
  program::Program program_;
  std::shared_ptr<const program::Plan> plan_;
  std::shared_ptr<program::ProgramRun> runner_;
  QString path_;
  QVector<double> live_;
  bool motionAllowed_ = false;
  QString motionWhy_;
  QString ended_;  // why the last run ended, shown until the next one
  int highlighted_ = -1;
  bool refreshing_ = false;

  QUndoStack* undo_ = nullptr;
  QTableWidget* points_ = nullptr;
  QTreeWidget* steps_ = nullptr;
  QVector<QDoubleSpinBox*> values_;
  QVector<QLabel*> valueLabels_;
  QPushButton *teachJoint_ = nullptr, *teachPose_ = nullptr, *goTo_ = nullptr, *applyPoint_ = nullptr;
  QPushButton *run_ = nullptr, *pause_ = nullptr, *step_ = nullptr, *stop_ = nullptr;
  QPushButton *undoButton_ = nullptr, *redoButton_ = nullptr;
  QSlider* override_ = nullptr;
  QLabel *overrideLabel_ = nullptr, *state_ = nullptr, *summary_ = nullptr;
  QTimer replan_, poll_;
};

}  // namespace wb::widgets
