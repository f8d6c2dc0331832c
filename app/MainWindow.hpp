#pragma once
#include <QMainWindow>
#include <memory>

#include "engine/ArmState.hpp"
#include "engine/LatestValue.hpp"
#include "model/RobotModel.hpp"

class QComboBox;
class QLabel;

namespace wb::coreqt {
class ArmStateSource;
}
namespace wb::widgets {
class ArmView;
class JointPanel;
class SplineErrorPanel;
class TrajectoryPanel;
}  // namespace wb::widgets

namespace wb::app {

/// The workbench window: the 3D arm view in the centre, panels in docks, a robot selector,
/// File -> Open robot file, and the tool pose in the status bar. Dock layout, geometry and
/// the last robot are remembered in QSettings.
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Switch to a shipped robot or a robot file. On failure: an error dialog (unless quiet),
  /// the current robot stays, and false.
  bool loadRobot(const QString& nameOrPath, bool quiet = false);
  const model::RobotModel* robot() const { return robot_.get(); }

  widgets::ArmView* armView() const { return armView_; }
  widgets::JointPanel* jointPanel() const { return jointPanel_; }
  widgets::TrajectoryPanel* trajectoryPanel() const { return trajectoryPanel_; }
  widgets::SplineErrorPanel* splineErrorPanel() const { return splineErrorPanel_; }
  QString poseText() const;
  /// Bring the "joints" or "trajectory" dock to the front of its tab group.
  void raisePanel(const QString& name);
  /// Publish joint values to the arm-state buffer (what the engine will do).
  void publishJoints(const QVector<double>& q);

 public slots:
  void openRobotFile();

 protected:
  void closeEvent(QCloseEvent* e) override;
  void showEvent(QShowEvent* e) override;

 private:
  void showArmState(const QVector<double>& q);
  void refreshRobotSelector();

  std::unique_ptr<model::RobotModel> robot_;
  engine::LatestValue<engine::ArmState> armState_;
  std::uint64_t sequence_ = 0;
  coreqt::ArmStateSource* armSource_ = nullptr;
  widgets::ArmView* armView_ = nullptr;
  widgets::JointPanel* jointPanel_ = nullptr;
  widgets::TrajectoryPanel* trajectoryPanel_ = nullptr;
  widgets::SplineErrorPanel* splineErrorPanel_ = nullptr;
  QComboBox* robotSelector_ = nullptr;
  QLabel* poseLabel_ = nullptr;
  bool firstLayout_ = false;
};

}  // namespace wb::app
