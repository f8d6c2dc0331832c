#pragma once
#include <QMainWindow>
#include <QVector4D>
#include <memory>

#include "engine/ArmState.hpp"
#include "engine/LatestValue.hpp"
#include "model/RobotModel.hpp"

class QComboBox;
class QLabel;

namespace wb::coreqt {
class ArmStateSource;
class EngineController;
}
namespace wb::widgets {
class ArmView;
class CameraPanel;
class IdentificationPanel;
class JitterPanel;
class ServoMonitorPanel;
class IoPanel;
class EncoderPanel;
class ControllerExplorerPanel;
class JogPanel;
class JointPanel;
class SplineErrorPanel;
class TrajectoryPanel;
}  // namespace wb::widgets

namespace wb::app {

class VisionBridge;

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
  widgets::JogPanel* jogPanel() const { return jogPanel_; }
  widgets::JitterPanel* jitterPanel() const { return jitterPanel_; }
  widgets::ControllerExplorerPanel* explorerPanel() const { return explorerPanel_; }
  widgets::CameraPanel* cameraPanel() const { return cameraPanel_; }
  widgets::IdentificationPanel* identificationPanel() const { return identPanel_; }
  widgets::ServoMonitorPanel* servoMonitorPanel() const { return servoPanel_; }
  widgets::IoPanel* ioPanel() const { return ioPanel_; }
  widgets::EncoderPanel* encoderPanel() const { return encoderPanel_; }
  /// The simulated robot's axis (from 1) answers as this identified model (JSON); the
  /// simulated link reconnects. False and the reason in the status bar when it does not fit.
  bool applyIdentifiedAxis(int axis, const QString& modelJson);
  VisionBridge* vision() const { return vision_; }
  /// Start the cameras: three synthetic views of the cell (what runs with no camera attached).
  bool startVision();
  /// The NMPC live on the engine: a sweep from the arm's position, spheres as obstacles, and
  /// the cameras' fused obstacles when the cameras run.
  void runNmpcLive(const QString& solver, const QString& horizon, const QVector<QVector4D>& spheres);
  coreqt::EngineController* engine() const { return engine_; }
  /// Start the engine on "sim" or "melfa://HOST[:PORT]" with the current robot. On failure
  /// the message goes to the jog panel and the status bar, and false.
  bool connectEngine(const QString& spec, double period = 3.5e-3);
  void disconnectEngine();
  /// Where the simulated arm starts at the next connect (empty: the robot's ready pose).
  void setSimulatedStart(const QVector<double>& q) { simStart_ = q; }
  QString poseText() const;
  /// Bring a dock ("joints", "trajectory", "jog", "spline_errors", "jitter", "controllers",
  /// "cameras") to the front of its tab group.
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
  void showLiveState(const QVector<double>& q);
  void runTrajectory();
  void toggleRecording(bool on);
  void moveTo(const QVector<double>& target);
  void refreshRobotSelector();

  std::shared_ptr<const model::RobotModel> robot_;
  engine::LatestValue<engine::ArmState> armState_;
  std::uint64_t sequence_ = 0;
  coreqt::ArmStateSource* armSource_ = nullptr;
  coreqt::ArmStateSource* liveSource_ = nullptr;  // the engine's arm state while connected
  coreqt::EngineController* engine_ = nullptr;
  widgets::JogPanel* jogPanel_ = nullptr;
  widgets::JitterPanel* jitterPanel_ = nullptr;
  widgets::ControllerExplorerPanel* explorerPanel_ = nullptr;
  widgets::CameraPanel* cameraPanel_ = nullptr;
  widgets::IdentificationPanel* identPanel_ = nullptr;
  widgets::ServoMonitorPanel* servoPanel_ = nullptr;
  widgets::IoPanel* ioPanel_ = nullptr;
  widgets::EncoderPanel* encoderPanel_ = nullptr;
  VisionBridge* vision_ = nullptr;
  qint64 previewUntilMs_ = 0;
  bool reconnectSim_ = false;
  QVector<double> simStart_;  // the trajectory preview owns the 3D view until then
  widgets::ArmView* armView_ = nullptr;
  widgets::JointPanel* jointPanel_ = nullptr;
  widgets::TrajectoryPanel* trajectoryPanel_ = nullptr;
  widgets::SplineErrorPanel* splineErrorPanel_ = nullptr;
  QComboBox* robotSelector_ = nullptr;
  QLabel* poseLabel_ = nullptr;
  bool firstLayout_ = false;
};

}  // namespace wb::app
