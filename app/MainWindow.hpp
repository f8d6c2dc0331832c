// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <QElapsedTimer>
#include <QMainWindow>
#include <QVector4D>
#include <memory>
#include <utility>

#include "nmpc/PlannedPath.hpp"
#include "engine/ArmState.hpp"
#include "engine/EngineCommand.hpp"
#include "concurrency/LatestValue.hpp"
#include "model/RobotModel.hpp"
#include "model/ToolSpec.hpp"
#include "session/Session.hpp"

class QAction;
class QComboBox;
class QDockWidget;
class QLabel;
class QMenu;
class QTimer;
class QToolButton;

namespace wb::coreqt {
class ArmStateSource;
class EngineController;
}  // namespace wb::coreqt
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
class ProgramPanel;
class ReplayPanel;
class JointPanel;
class SplineErrorPanel;
class TrajectoryPanel;
class StopGuard;
}  // namespace wb::widgets

namespace wb::app {

class VisionBridge;
class ProgramBridge;
class SessionKeeper;

/// The workbench window: the 3D arm view in the centre, panels in docks (one table builds
/// them and the View menu), a robot selector, the E-STOP that nothing blocks (StopGuard), the
/// stop state shown on the toolbar, the 3D view, the status bar and every motion control, and
/// the tool pose in the status bar. Layout, geometry and the last robot are remembered in
/// QSettings; the first window fits the screen.
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Switch to a shipped robot or a robot file. On failure: an error dialog (unless quiet),
  /// the current robot stays, `why` says why, and false.
  bool loadRobot(const QString& nameOrPath, bool quiet = false, QString* why = nullptr);
  const model::RobotModel* robot() const { return robot_.get(); }
  /// The tool the robot carries now (TCP from the flange, payload).
  const model::ToolSpec& tool() const { return tool_; }
  /// Carry `t` (the robot as loaded with this TCP and payload); a connected simulated arm is
  /// reconnected (re-homed), a real link disconnected. `save`: keep it in the tool file.
  /// `armStopped`: the caller has just stopped the arm (its status shows it at the next poll).
  bool applyTool(const model::ToolSpec& t, bool save, QString* why = nullptr, bool armStopped = false);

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
  widgets::ProgramPanel* programPanel() const { return programPanel_; }
  widgets::ReplayPanel* replayPanel() const { return replayPanel_; }
  /// A recording shown in the 3D view (the Replay dock's cursor) instead of the live arm.
  bool replaying() const { return replaying_; }
  /// Back to the live arm in the 3D view.
  void endReplay();
  ProgramBridge* programs() const { return programs_; }
  SessionKeeper* sessions() const { return sessions_; }
  /// What a person set up, for a session file.
  session::Session captureSession(bool withLayout = true) const;
  /// What the robot loaded is, as a session names it (the name it was loaded by, or its file).
  const session::RobotRef& robotRef() const { return robotRef_; }
  /// Set the window up as the session says; a section it leaves out goes to what the window
  /// starts with. Returns what could not be applied (each part named, left at its default).
  /// The arm is never moved by it: a pose is applied only while no link is connected.
  QStringList applySession(const session::Session& s);
  /// The title: the session's file (marked while unsaved), the workbench and the robot.
  void updateTitle();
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
  static constexpr double kDefaultPeriod = 3.5e-3;  ///< s, the MELFA real-time period
  /// Connect a link; false with the reason in the Jog dock, the status bar and `why`.
  bool connectEngine(const QString& spec, double period = kDefaultPeriod, QString* why = nullptr);
  void disconnectEngine();
  /// Where the simulated arm starts at the next connect (empty: the robot's ready pose).
  void setSimulatedStart(const QVector<double>& q) { simStart_ = q; }
  QString poseText() const;
  /// Where the window goes: the saved rectangle when it fits the available screen area (moved
  /// inside it), else 90 % of that area, centred.
  static QRect initialGeometry(const QRect& available, const QRect& saved);
  /// Stop now, whatever has focus (the engine takes it within one cycle). `how` is shown.
  void eStopNow(const QString& how);
  widgets::StopGuard* stopGuard() const { return stopGuard_; }
  QWidget* toolbarEStop() const;
  QToolButton* stopStateButton() const { return stopState_; }
  QLabel* stopStatusLabel() const { return stopLabel_; }
  QMenu* viewMenu() const { return viewMenu_; }
  QMenu* helpMenu() const { return helpMenu_; }
  /// Every dock's object name, in the View menu's order.
  QStringList dockNames() const;
  /// While connected: ask before a change that restarts the arm (a simulated one is re-homed,
  /// a real link disconnected) and stop it if it moves. True when there is no arm or on Yes.
  bool confirmArmRestart(const QString& title, const QString& change);
  /// Ask before switching the robot while connected (the arm is re-homed), then load it.
  bool requestRobot(const QString& nameOrPath);
  /// The About text: version, licence, build's library versions, the source thesis.
  static QString aboutText();
  static QString shortcutsText();
  /// The user manual that ships with the program (empty when not found).
  static QString manualPath();
  /// Open at this size instead of the saved or fitted one (--size); before show().
  void setInitialSize(const QSize& size);
  /// Save geometry and dock layout (on close and when the application quits).
  void saveLayout();
  /// Bring a dock (by the name in dockNames(), e.g. "jog" or "identification") to the front of
  /// its tab group.
  void raisePanel(const QString& name);
  /// Publish joint values to the arm-state buffer (what the engine will do).
  void publishJoints(const QVector<double>& q);

  /// Run the Trajectory panel's trajectory on the engine (after a move to its start).
  void runTrajectory();

 public slots:
  void openRobotFile();
  /// File → Tool and payload: the TCP and payload dialog; applied to the robot (the arm is
  /// asked for first when connected) and kept beside the robot file.
  void editTool();

 protected:
  void closeEvent(QCloseEvent* e) override;
  void showEvent(QShowEvent* e) override;

 private:
  void buildDocks();
  void buildMenus();
  void buildToolbar();
  void wirePanels();
  void wireEngine();
  void restoreLayout();
  void showEngineStatus(const wb::engine::EngineStatus& s);
  void showStopped(const QString& reason, bool canReset);
  void applyMotionLock();
  void updateRunAvailability();
  void showArmState(const QVector<double>& q);
  void showLiveState(const QVector<double>& q);
  void showReplayPose(const QVector<double>& measured, const QVector<double>& commanded, const QString& banner);
  void toggleRecording(bool on);
  void moveTo(const QVector<double>& target);
  void refreshRobotSelector();

  /// The robot the panels and the engine use (robot_): the robot as loaded (arm_) carrying
  /// the tool (tool_).
  void installRobot(std::shared_ptr<const model::RobotModel> m);
  /// The tool kept for this robot (its tool file beside the robot file, or the one kept in the
  /// workbench's data folder for a shipped robot), else the robot's own; `note` says which.
  model::ToolSpec savedToolFor(const model::RobotModel& arm, const QString& spec, QString* note) const;
  QString toolFileFor(const QString& spec) const;
  std::shared_ptr<const model::RobotModel> robot_;
  std::shared_ptr<const model::RobotModel> arm_;
  model::ToolSpec tool_;
  concurrency::LatestValue<engine::ArmState> armState_;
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
  /// The live full-horizon MPC's planned tool path, drawn while it runs (null otherwise).
  std::shared_ptr<nmpc::PlannedPathFeed> plan_;
  void showPlannedPath();
  widgets::ProgramPanel* programPanel_ = nullptr;
  widgets::ReplayPanel* replayPanel_ = nullptr;
  bool replaying_ = false;
  bool replayRoom_ = false;  // give the Replay dock half the height once the window is shown
  QVector<double> liveQ_;  // the arm as it is, shown again when a replay ends
  ProgramBridge* programs_ = nullptr;
  SessionKeeper* sessions_ = nullptr;
  session::Session defaults_;  // the sections a session may leave out, as the window starts
  session::RobotRef robotRef_;  // how the current robot was loaded (a shipped name or its file)
 public:
  /// Set by applySession when the pose was not applied because an arm is connected.
  QString takePoseNote() { return std::exchange(poseNote_, QString()); }

 private:
  QString poseNote_;
  QElapsedTimer liveMoved_;     // since the live arm last moved (a replay does not hide a moving arm)
  bool reconnectSim_ = false;
  QVector<double> simStart_;
  widgets::StopGuard* stopGuard_ = nullptr;
  QAction* estop_ = nullptr;
  QToolButton* stopState_ = nullptr;
  QAction* stopStateAction_ = nullptr;
  QLabel* stopLabel_ = nullptr;
  QMenu *viewMenu_ = nullptr, *helpMenu_ = nullptr;
  QVector<QDockWidget*> docks_;
  QString stopReason_;  // empty while the engine runs normally
  QTimer* ghostTimer_ = nullptr;
  QRect intended_;
  widgets::ArmView* armView_ = nullptr;
  widgets::JointPanel* jointPanel_ = nullptr;
  widgets::TrajectoryPanel* trajectoryPanel_ = nullptr;
  widgets::SplineErrorPanel* splineErrorPanel_ = nullptr;
  QComboBox* robotSelector_ = nullptr;
  QLabel* poseLabel_ = nullptr;
  bool firstLayout_ = false;
};

}  // namespace wb::app
